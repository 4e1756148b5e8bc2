"""Validated parameters, natural frequencies and validity limits: numpy only, no numba."""

from .four_bar import FourBar
from .mechanism import FIELD_DESCRIPTIONS, THESIS_EXAMPLE_SOURCE, Mechanism

#: The parameter class of each linkage, by its name in ``flexmech.solve.linkages``.
LINKAGE_CLASSES = {"slider-crank": Mechanism, "four-bar": FourBar}

__all__ = ["FIELD_DESCRIPTIONS", "LINKAGE_CLASSES", "THESIS_EXAMPLE_SOURCE", "FourBar", "Mechanism"]
