"""The state check every integrator applies after each step."""

from __future__ import annotations

import math

from numba import njit

from .layout import DIVERGED, NONFINITE, OK


@njit(cache=True, _nrt=False)
def check_state(v, vd, c, bound):
    """Status of case ``c`` of a block after a step: OK, NONFINITE or DIVERGED.

    A deflection larger than ``bound`` (the link length [m]) counts as growing without
    bound: the small-deflection model has no meaning there, and the case is stopped.

    Parameters
    ----------
    v, vd : ndarray, shape (n, B)
        Deflections [m] and their rates [m/s] of the block, cases innermost.
    c : int
        The case (column) to check.
    bound : float
        Largest allowed |v_i| [m] (``p[c, P_BOUND]``: the coupler length L3).

    Returns
    -------
    int
        ``OK``, ``NONFINITE`` (a v_i or dv_i is NaN or infinite) or ``DIVERGED``
        (|v_i| > ``bound``), the codes of ``flexmech.core.layout``.
    """
    # A first pass with no exit per station: |v_i| <= bound is false for a NaN
    # or infinite v_i too, dv_i - dv_i == 0 false for a NaN or infinite dv_i. Only a case
    # that fails it is scanned in order, for the station and the kind of its first fault.
    ok = True
    for i in range(v.shape[0]):
        ok &= (abs(v[i, c]) <= bound) & (vd[i, c] - vd[i, c] == 0.0)
    if ok:
        return OK
    for i in range(v.shape[0]):
        if not (math.isfinite(v[i, c]) and math.isfinite(vd[i, c])):
            return NONFINITE
        if abs(v[i, c]) > bound:
            return DIVERGED
    return OK
