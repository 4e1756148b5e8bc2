"""flexmech: dynamics of planar mechanisms with elastic links."""

__version__ = "0.1.0"

from .kernel_cache import ensure_consistent as _ensure_consistent  # noqa: E402

_ensure_consistent()

from .parameters import Mechanism, ParameterError  # noqa: E402
from .simulation import simulate  # noqa: E402
from .solver import Settings, SolverError  # noqa: E402
from .validity import FlexmechWarning  # noqa: E402

__all__ = ["FlexmechWarning", "Mechanism", "ParameterError", "Settings", "SolverError", "simulate", "__version__"]
