"""The Mathieu equation as a system the integrators step: the check of the periodic solvers.

x'' + omega2^2 (delta + eps cos theta2) x = 0 with theta2 = omega2 t, i.e. at omega2 = 1
the Mathieu equation x'' + (delta + eps cos t) x = 0, whose stability chart is known
(Nayfeh & Mook 1979, sec. 5.2). It is not a linkage: it follows the array protocol of
``flexmech.core.eom`` only as far as ``generalized_alpha`` needs (the crank-angle table
and the response), so that the monodromy of the stability charts
(``flexmech.solve.floquet``) runs through the same kernel for it as for the coupler.
Its "geometry" is (delta, eps); its elastic coordinates are independent copies of x.
"""

from __future__ import annotations

import math

from numba import njit

from .layout import P_OMEGA2


@njit(cache=True, _nrt=False)
def rigid_table(theta0, dtheta, delta, eps, table):
    """Tabulate delta + eps cos theta2 on a uniform grid (column 0 of ``table``).

    Parameters
    ----------
    theta0, dtheta : float
        First angle and spacing of the grid [rad].
    delta, eps : float
        The Mathieu parameters [1].
    table : ndarray, shape (rows, width >= 1)
        Output: table[k, 0] = delta + eps cos(theta0 + k dtheta) [1]; other columns unused.
    """
    for k in range(table.shape[0]):
        table[k, 0] = delta + eps * math.cos(theta0 + k * dtheta)


@njit(cache=True, _nrt=False)
def response(rigid_tables, table_of_case, row, v, p, vdd):
    """x'' = -omega2^2 (delta + eps cos theta2) x for a block, from a row of the table.

    Parameters
    ----------
    rigid_tables : ndarray, shape (tables, rows, width)
        Tables of ``rigid_table`` [1].
    table_of_case : ndarray of int64, shape (B,)
        The table of each case.
    row : int
        The table row at the angle of this evaluation.
    v : ndarray, shape (n, B)
        The coordinates x (n independent copies per case).
    p : ndarray, shape (B, N_CONSTANTS)
        Constants of each case: only ``P_OMEGA2`` [rad/s] is read.
    vdd : ndarray, shape (n, B)
        Output: x'' [1/s^2 times the unit of x].
    """
    for c in range(v.shape[1]):
        om = p[c, P_OMEGA2]
        k = om * om * rigid_tables[table_of_case[c], row, 0]
        for i in range(v.shape[0]):
            vdd[i, c] = -k * v[i, c]
