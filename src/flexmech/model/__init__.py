"""Validated parameters, natural frequencies and validity limits: numpy only, no numba."""

from ..errors import ParameterError
from .four_bar import FourBar
from .mechanism import FIELD_DESCRIPTIONS, THESIS_EXAMPLE_SOURCE, Mechanism

#: The parameter class of each linkage, by its name in ``flexmech.solve.linkages``.
LINKAGE_CLASSES = {"slider-crank": Mechanism, "four-bar": FourBar}


def linkage_class(name: str) -> type:
    """The parameter class of the linkage named ``name`` (``LINKAGE_CLASSES``).

    Parameters
    ----------
    name : str
        ``"slider-crank"`` or ``"four-bar"``.

    Returns
    -------
    type
        ``Mechanism`` or ``FourBar``.

    Raises
    ------
    ParameterError
        In one line, naming the linkages there are.
    """
    if name not in LINKAGE_CLASSES:
        raise ParameterError(
            f"linkage = {name!r} is not allowed: choose "
            f"{' or '.join(repr(k) for k in LINKAGE_CLASSES)}"
        )
    return LINKAGE_CLASSES[name]


__all__ = [
    "FIELD_DESCRIPTIONS",
    "LINKAGE_CLASSES",
    "THESIS_EXAMPLE_SOURCE",
    "FourBar",
    "Mechanism",
    "linkage_class",
]
