"""Numba kernels on arrays and floats: kinematics, equations of motion, integrators.

Nothing here imports anything else of flexmech. The array layouts the kernels share
with their callers are in ``layout``; ``eom`` is the one table of linkages at kernel
level; ``rk4`` and ``generalized_alpha`` step any of them. Every kernel is defined
while numba's cache points at a folder named by a digest of these sources (``cache``).
"""

from .cache import kernel_cache_dir

with kernel_cache_dir():  # the kernels bind their numba cache folder as they are defined
    from . import banded, beam, eom, generalized_alpha, rk4, status  # noqa: F401
    from .four_bar import kinematics as four_bar_kinematics  # noqa: F401
    from .slider_crank import coupler, foreshortening, kinematics  # noqa: F401
