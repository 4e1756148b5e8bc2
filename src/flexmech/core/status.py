"""The state check every integrator applies after each step."""

from __future__ import annotations

import math

from numba import njit

from .layout import DIVERGED, NONFINITE, OK


@njit(cache=True)
def check_state(v, vd, c, bound):
    """OK, NONFINITE or DIVERGED for case c of the block (v, vd), each of shape (n, B).

    A deflection larger than ``bound`` (the link length [m]) counts as growing without
    bound: the small-deflection model has no meaning there, and the case is stopped.
    """
    for i in range(v.shape[0]):
        if not (math.isfinite(v[i, c]) and math.isfinite(vd[i, c])):
            return NONFINITE
        if abs(v[i, c]) > bound:
            return DIVERGED
    return OK
