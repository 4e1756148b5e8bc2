"""flexmech: dynamics of planar mechanisms with elastic links."""

__version__ = "0.1.0"

from .kernel_cache import kernel_cache_dir as _kernel_cache_dir  # noqa: E402

with _kernel_cache_dir():  # the kernels bind their numba cache folder as they are defined
    from . import integrators, kinematics, lumped  # noqa: E402,F401

from .parameters import Mechanism, ParameterError  # noqa: E402
from .simulation import simulate  # noqa: E402
from .solver import Settings, SolverError  # noqa: E402
from .validity import FlexmechWarning  # noqa: E402

__all__ = ["FlexmechWarning", "Mechanism", "ParameterError", "Settings", "SolverError", "simulate", "__version__"]
