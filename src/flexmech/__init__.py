"""flexmech: dynamics of planar mechanisms with elastic links.

The public API: ``simulate`` one case, the ``Mechanism`` and ``Settings`` it is made of,
the errors and the warning category. The layers beneath are described in
``docs/architecture.md``; names, frames and units in ``docs/conventions.md``.
"""

from ._version import __version__
from .errors import DatasetError, FlexmechWarning, ParameterError, SolverError
from .io.case import simulate
from .model.mechanism import Mechanism
from .solve.settings import Settings

__all__ = [
    "DatasetError",
    "FlexmechWarning",
    "Mechanism",
    "ParameterError",
    "Settings",
    "SolverError",
    "simulate",
    "__version__",
]
