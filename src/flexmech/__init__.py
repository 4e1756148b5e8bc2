"""flexmech: dynamics of planar mechanisms with elastic links."""

from .parameters import Mechanism, ParameterError

__version__ = "0.1.0"
__all__ = ["Mechanism", "ParameterError", "__version__"]
