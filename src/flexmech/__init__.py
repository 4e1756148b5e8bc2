"""flexmech: dynamics of planar mechanisms with elastic links."""

__version__ = "0.1.0"

from .parameters import Mechanism, ParameterError  # noqa: E402
from .simulation import simulate  # noqa: E402
from .solver import Settings, SolverError  # noqa: E402

__all__ = ["Mechanism", "ParameterError", "Settings", "SolverError", "simulate", "__version__"]
