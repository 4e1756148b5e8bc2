"""The lumped-mass model of the elastic coupler: its equation of motion, in one place.

Çömen (2011), Sections 2.2-2.4, eqs. 2.65-2.85, with the corrections listed in
``docs/conventions.md`` (errata); the derivation is in ``docs/model.md``.

n equal masses m = M3/n sit at x_i = (2i-1) l, l = L3/(2n) (2.66, 2.67); v_i is the
deflection along the coupler's j axis. With the local accelerations (2.69, 2.70)

    a_xi = aA_x - omega3^2 x_i - alpha3 v_i - 2 omega3 dv_i
    a_yi = aA_y + alpha3 x_i - omega3^2 v_i + ddv_i

the D'Alembert forces D = -m a (2.71, 2.72), the joint forces (2.73-2.77, corrected),
the bending moment of the left part (2.78) and the difference operator (2.82, 2.83),
the beam equation EI (d2v/dx2)_i = M_i becomes, with w_i = a_yi (transverse
acceleration of mass i),

    m (G + c v x^T) w = EI K v - N(v, dv),           c = tan(theta3)/L3,

where G_ij = x_<(L3 - x_>)/L3 is the Green's matrix of the pinned beam, K the
difference operator of 2.82 and N collects the axial (D_x) terms and the slider force.
G^-1 = T is tridiagonal (``flexmech.core.beam``), and x^T T = (L3/l) e_n^T, so the
Sherman-Morrison formula gives w in O(n) without any linear solve. The linearised
variant drops every product of v with v, dv or ddv.

Every kernel works on a block of B cases in lockstep: deflections are arrays (n, B),
cases innermost, so that the same arithmetic for many cases vectorises; a single case
is a block of one. The constants travel as rows of ``p`` (B, N_CONSTANTS) (layout:
``flexmech.core.layout``), the crank-angle terms as rows of a table of ``rigid_terms``
for each length ratio (``rigid_tables``).
Kernels are compiled without fastmath: with it, code compiled in-process and code
loaded from numba's cache round differently (seen: 4e-18 m), and archived datasets
must not depend on which process compiled the kernel.
"""

from __future__ import annotations

import math

from numba import njit

from ..beam import apply_T, finish_link, summarise_link, t_station
from ..layout import (
    P_ALPHA,
    P_BETA,
    P_EI,
    P_L,
    P_L3,
    P_M,
    P_M4,
    P_OMEGA2,
    P_SIGMA,
    S_PEAK_FA,
    S_PEAK_FB,
    S_PEAK_MID,
)
from .kinematics import coupler_angle

#: Number of crank-angle dependent terms returned by ``rigid_terms``.
N_RIGID = 8
#: Rows of the per-station scratch ``work`` (N_WORK, n, B) of ``coupler_response``.
N_WORK = 5
#: Rows of the per-case scratch ``acc`` (N_ACC, B) of ``coupler_response``; the last
#: three hold 1/(2l), 1/m and 1/L3 (divisions hoisted out of the loops over stations).
N_ACC = 18
A_INV2L, A_INV_M, A_INV_L3 = 15, 16, 17
#: Joint force components of ``forces``: F23_x, F23_y, F43_x, F43_y.
N_FORCES = 4


@njit(cache=True)
def rigid_terms(theta2, lam, eps):
    """The crank-angle dependent terms of the equation of motion, at theta2 [rad].

    For length ratio lam = L2/L3 and offset ratio eps = e/L3 (the slider's line at Y = e,
    ``kinematics``), in units of omega2 = 1 rad/s, L3 = 1 m, M4 = 1 kg:
    (aA_x, aA_y, omega3^2, alpha3, omega3, F43_X sec theta3, tan theta3, cos theta3),
    i.e. the crank-pin acceleration in the coupler frame (first terms of 2.69, 2.70), the
    coupler's rates (2.19, 2.25), the slider force F43_X = -M4 dds4 (2.77 corrected)
    divided by cos theta3 as it enters 2.75, and the coupler's direction. A case scales
    them by L3 omega2^2, omega2^2, omega2^2, omega2, M4 L3 omega2^2, 1 and 1
    (``case_rigid``, which reads the first seven). They depend on theta2 alone, so a
    fixed-step integrator tabulates them over one revolution, once for all the cases of
    a block.

    Parameters
    ----------
    theta2 : float
        Crank angle [rad].
    lam : float
        Length ratio L2/L3 [1], in (0, 1).
    eps : float
        Offset ratio e/L3 [1], lam + abs(eps) < 1.

    Returns
    -------
    aAx, aAy : float
        Crank-pin acceleration along the coupler's i and j axes [units of L3 omega2^2].
    omega3_sq : float
        omega3^2 [units of omega2^2].
    alpha3 : float
        Coupler angular acceleration [units of omega2^2] (2.25, alpha2 = 0).
    omega3 : float
        Coupler angular velocity [units of omega2] (2.19).
    FX_sec : float
        F43_X / cos theta3 [units of M4 L3 omega2^2] (2.75, 2.77 corrected).
    tan_theta3 : float
        tan theta3 [1].
    cos_theta3 : float
        cos theta3 [1] (the foreshortening model's, ``foreshortening._chord_terms``).
    """
    th3, om3, al3 = coupler_angle(theta2, lam, 1.0, eps)
    c2 = math.cos(theta2)
    s2 = math.sin(theta2)
    c3 = math.cos(th3)
    s3 = math.sin(th3)
    w33 = om3 * om3
    aAx = -lam * (c2 * c3 + s2 * s3)
    aAy = lam * (c2 * s3 - s2 * c3)
    FX = lam * c2 + w33 * c3 + al3 * s3
    return aAx, aAy, w33, al3, om3, FX / c3, s3 / c3, c3


@njit(cache=True)
def rigid_table(theta0, dtheta, lam, eps, table):
    """Tabulate ``rigid_terms`` on a uniform grid of crank angles.

    Parameters
    ----------
    theta0, dtheta : float
        First crank angle and spacing of the grid [rad].
    lam, eps : float
        Length ratio L2/L3 and offset ratio e/L3 [1].
    table : ndarray, shape (rows, N_RIGID)
        Output: table[k] = rigid_terms(theta0 + k dtheta, lam, eps).
    """
    for k in range(table.shape[0]):
        terms = rigid_terms(theta0 + k * dtheta, lam, eps)
        for c in range(N_RIGID):
            table[k, c] = terms[c]


@njit(cache=True, _nrt=False)
def case_rigid(rigid_tables, table_of_case, row, p, acc):
    """acc[0:7, c] = the terms of rigid_tables[table_of_case[c], row] scaled to case c.

    The scale factors are those of ``rigid_terms``; shapes as in ``coupler_response``.

    Parameters
    ----------
    rigid_tables : ndarray, shape (tables, rows, N_RIGID)
        Tables of ``rigid_terms`` [scaled units, see ``rigid_terms``].
    table_of_case : ndarray of int64, shape (B,)
        The table of each case.
    row : int
        The row of the tables to read.
    p : ndarray, shape (B, N_CONSTANTS)
        Constants of each case (``flexmech.core.layout``): omega2, L3 and M4 are read.
    acc : ndarray, shape (N_ACC, B)
        Output: rows 0-6 get aA_x, aA_y [m/s^2], omega3^2 [1/s^2], alpha3 [rad/s^2],
        omega3 [rad/s], F43_X sec theta3 [N], tan theta3 [1] of each case.
    """
    for c in range(p.shape[0]):
        t = table_of_case[c]
        om = p[c, P_OMEGA2]
        w2 = om * om
        a = p[c, P_L3] * w2
        acc[0, c] = rigid_tables[t, row, 0] * a
        acc[1, c] = rigid_tables[t, row, 1] * a
        acc[2, c] = rigid_tables[t, row, 2] * w2
        acc[3, c] = rigid_tables[t, row, 3] * w2
        acc[4, c] = rigid_tables[t, row, 4] * om
        acc[5, c] = rigid_tables[t, row, 5] * p[c, P_M4] * a
        acc[6, c] = rigid_tables[t, row, 6]


@njit(cache=True, _nrt=False)
def rayleigh_damping(vd, p, work, acc, vdd):
    """Subtract Rayleigh damping from the accelerations of a block: ddv -= (alpha + beta S) dv.

    In the accelerations' own coordinates, where the coupler at rest reads
    ddv + S v = ..., S = (EI/m) T W^-1 T, so that mode k has the damping ratio
    alpha/(2 omega_k) + beta omega_k/2 (``docs/model.md``, section 7). Applied in O(n)
    with two passes of T; nothing is done when no case of the block is damped. Shared by
    every model of every link (``eom.damping``): the damping is a transverse force on
    each mass that the balances see only through D_y + (force) = -m w, so it comes after
    the undamped solve and leaves the joint forces alone.

    Parameters
    ----------
    vd : ndarray, shape (n, B)
        Deflection rates [m/s].
    p : ndarray, shape (B, N_CONSTANTS)
        Constants of each case: ``P_ALPHA`` [1/s], ``P_BETA`` [s], ``P_EI`` are read.
    work : ndarray, shape (rows >= 5, n, B)
        Scratch: rows 0, 2 and 4 are overwritten (the other rows are left alone).
    acc : ndarray, shape (N_ACC, B)
        Per-case scratch holding 1/(2l) [1/m] and 1/m [1/kg] in the rows ``A_INV2L`` and
        ``A_INV_M``.
    vdd : ndarray, shape (n, B)
        Accelerations [m/s^2], damped in place.
    """
    n = vd.shape[0]
    B = vd.shape[1]
    damped = False
    for c in range(B):
        if p[c, P_ALPHA] != 0.0 or p[c, P_BETA] != 0.0:
            damped = True
    if not damped:
        return
    end_weight = end_weight_of(n)
    for i in range(n):
        for c in range(B):
            work[4, i, c] = vd[i, c]
    apply_T(work, 4, 0, acc, A_INV2L, n)
    for i in range(n):
        w_factor = end_weight if (i == 0 or i == n - 1) else 1.0
        for c in range(B):
            work[0, i, c] *= w_factor * acc[A_INV2L, c]
    apply_T(work, 0, 2, acc, A_INV2L, n)
    for i in range(n):
        for c in range(B):
            s_dv = p[c, P_EI] * acc[A_INV_M, c] * work[2, i, c]
            vdd[i, c] -= p[c, P_ALPHA] * vd[i, c] + p[c, P_BETA] * s_dv


@njit(cache=True, _nrt=False)
def coupler_response(rigid_tables, table_of_case, row, v, vd, p, nonlinear, vdd, work, acc, forces):
    """Accelerations ddv_i of the lumped coupler, and its joint forces, for a block of cases.

    Parameters
    ----------
    rigid_tables : ndarray, shape (tables, rows, N_RIGID)
        Tables of ``rigid_terms`` on a crank-angle grid, one per (L2/L3, step), shared by
        the cases that have them [scaled units, see ``rigid_terms``].
    table_of_case : ndarray of int64, shape (B,)
        The table of each case.
    row : int
        The row of the tables at the crank angle of this evaluation.
    v, vd : ndarray, shape (n, B)
        Deflections [m] and their rates [m/s], cases innermost.
    p : ndarray, shape (B, N_CONSTANTS)
        Constants of each case (``flexmech.core.layout``).
    nonlinear : int or bool
        The model code (``flexmech.core.layout``): ``MODEL_NONLINEAR`` (or True), all
        terms of 2.79; ``MODEL_LINEAR`` (0, False), the variant linearised in v. The
        foreshortening model has a kernel of its own (``foreshortening``), which the
        callers branch to.
    vdd : ndarray, shape (n, B)
        Output: the accelerations ddv_i [m/s^2].
    work : ndarray, shape (N_WORK, n, B)
        Scratch per station: 0 D_x [N], 1 z = T v [1], 2 r [N m], 3 T r, then w
        [m/s^2], 4 a copy of v [m] (rows 0, 2, 4 are reused by the damping); row 1 is
        read afterwards by ``bending_moments``. A block of one leaves rows 3 and 4 alone
        (its T r and w are not stored).
    acc : ndarray, shape (N_ACC, B)
        Scratch per case (rows 0-6 the scaled ``rigid_terms`` of ``case_rigid``, sums,
        and 1/(2l) [1/m], 1/m [1/kg], 1/L3 [1/m] in the rows ``A_INV2L``, ``A_INV_M``,
        ``A_INV_L3``); the 1/(2l) row is read afterwards by ``bending_moments``.
    forces : ndarray, shape (B, 4)
        Output: the joint forces on the coupler in its own frame [N], x along A->B:
        F23_x, F23_y (by the crank at A), F43_x, F43_y (by the slider at B).

    Notes
    -----
    The accelerations are undamped: ``eom.evaluate`` subtracts Rayleigh damping after
    (``rayleigh_damping``), which leaves the joint forces alone. Rows 0, 2 and 4 of
    ``work`` are free afterwards (the damping's scratch).
    """
    case_rigid(rigid_tables, table_of_case, row, p, acc)
    coupler_solve(v, vd, p, nonlinear, vdd, work, acc, forces)


# The equations of ``coupler_solve``, one station (or one case) at a time, on scalars: the
# block's loops (cases innermost) and a single case's (sums in registers) call the same
# functions, so that each equation is written once. Inlined: they are the loops' bodies.


@njit(cache=True, inline="always")
def _axial_station(j, l, m, aAx, w33, alpha3, omega3, vj, vdj, nonlinear, s_dx, s_dxv, s_p):
    """Axial D'Alembert force D_xj = -m a_xj of mass j (2.69, 2.71) and the running sums.

    Returns (D_xj as it multiplies v: its rigid part alone in the linearised model, sum
    D_x, sum of the D_x that multiply v, P = sum v D_x), the sums with mass j added.
    """
    xj = (2.0 * j + 1.0) * l
    rigid = -m * (aAx - w33 * xj)
    elastic = m * (alpha3 * vj + 2.0 * omega3 * vdj)
    dv = rigid + elastic if nonlinear else rigid
    return dv, s_dx + (rigid + elastic), s_dxv + dv, s_p + vj * dv


@njit(cache=True, inline="always")
def _moment_station(i, l, vi, dvi, zi, inv_w, EI, fx, tan3, inv_L3, s_dxv, P, nonlinear, s_vd, s_d):
    """r_i = EI (K v)_i - N_i at mass i, with the prefix sums (sum_{j<=i} v_j D_xj,
    sum_{j<=i} D_xj) carried in and out: N_i = v_i FX sec + sum_{j<=i} v_j Dx_j -
    (x_i/L3) P + v_i sum_{j>i} Dx_j + c v_i P, c = tan theta3/L3 (2.78 with 2.73-2.76, the
    corrected 2.79; K = -W^-1 T, 2.82, 2.83, z = T v, inv_w = 1/W_i)."""
    xi = (2.0 * i + 1.0) * l
    s_vd += vi * dvi
    s_d += dvi
    Ni = vi * fx + s_vd - xi * P * inv_L3 + vi * (s_dxv - s_d)
    if nonlinear:
        Ni += tan3 * inv_L3 * vi * P
    return -EI * zi * inv_w - Ni, s_vd, s_d


@njit(cache=True, inline="always")
def _gain(tan3, l, r_last, v_last):
    """Sherman-Morrison gain of m (G + c v x^T) w = r, with x^T T = (L3/l) e_n^T."""
    k = tan3 / l
    return k * r_last / (1.0 + k * v_last)


@njit(cache=True, inline="always")
def _rigid_moment_station(j, l, aAy, alpha3, s0):
    """The linearised model's S0 = x^T (aA_y + alpha3 x), mass j added."""
    xj = (2.0 * j + 1.0) * l
    return s0 + xj * (aAy + alpha3 * xj)


@njit(cache=True, inline="always")
def _transverse_station(i, l, tri, zi, vi, g, cc, inv_m, nonlinear, aAy, alpha3, w33, s_w, s_xw):
    """w_i (transverse acceleration of mass i) from (T r)_i and z_i = (T v)_i, ddv_i, and
    the running sums (sum w, sum x w): g the Sherman-Morrison gain, or in the linearised
    model S0 with cc = tan theta3/L3 (the rank-one term at its rigid value)."""
    if nonlinear:
        wi = (tri - g * zi) * inv_m
    else:
        wi = tri * inv_m - cc * zi * g
    xi = (2.0 * i + 1.0) * l
    vddi = wi - (aAy + alpha3 * xi - w33 * vi)
    return wi, vddi, s_w + wi, s_xw + xi * wi


@njit(cache=True, inline="always")
def _joint_forces(m, s_w, s_xw, P, inv_L3, fx, tan3, s_dx):
    """Joint forces with D_yj = -m w_j: 2.73, 2.74, 2.75 (corrected), 2.76:
    (F23_x, F23_y, F43_x, F43_y)."""
    F43y = (m * s_xw + P) * inv_L3
    F43x = fx + F43y * tan3
    return -F43x - s_dx, -F43y + m * s_w, F43x, F43y


# Inlined: its callers are one right-hand side each (``coupler_response``, and the elastic
# four-bar's, which calls it for each of its links).
@njit(cache=True, inline="always")
def coupler_solve(v, vd, p, nonlinear, vdd, work, acc, forces):
    """``coupler_response`` after its crank-angle terms: the accelerations and joint forces
    of a pinned-pinned lumped link whose frame's terms are in rows 0-6 of ``acc``.

    Rows 0-6 hold, per case, the acceleration of the link's first pin in its frame
    (aA_x, aA_y [m/s^2]), the frame's omega^2 [1/s^2], alpha [rad/s^2] and omega [rad/s],
    and the condition at its second pin, F_x = acc[5] + acc[6] F_y [N, 1], with (F_x,
    F_y) the force on the link there in its frame: the slider's (F43_X sec theta3, tan
    theta3), a rigid rocker's, or a given axial force (acc[6] = 0).

    Parameters
    ----------
    v, vd : ndarray, shape (n, B)
        The link's deflections [m] and rates [m/s].
    p : ndarray, shape (B, N_CONSTANTS)
        The link's constants (its length in ``P_L3``, its lumped mass, EI, spacing).
    nonlinear : int or bool
        The model code, as ``coupler_response``.
    vdd : ndarray, shape (n, B)
        Output: the accelerations [m/s^2].
    work : ndarray, shape (N_WORK, n, B)
        Scratch, as ``coupler_response``.
    acc : ndarray, shape (N_ACC, B)
        Rows 0-6 as above (read); the rest scratch, as ``coupler_response``.
    forces : ndarray, shape (B, >= 4)
        Output: the forces on the link at its first and second pin in its frame [N].

    Notes
    -----
    The equations are the station functions above (``_axial_station`` ...); a block of
    one runs them in loops of its own, with the per-case constants and sums in scalars
    (in the block's loops they live in rows of ``acc``, which the compiler must reload
    at every station), the same arithmetic in the same order: the same numbers.
    """
    B = v.shape[1]
    inverses(p, acc, B)
    if v.shape[0] == 0:
        _rigid_solve(p, acc, forces, B)
        return
    end_weight = end_weight_of(v.shape[0])
    if B == 1:
        # The model's branches taken out of the loops (numba folds the constant).
        if nonlinear:
            _solve_one(v, vd, p, True, vdd, work, acc, forces, end_weight)
        else:
            _solve_one(v, vd, p, False, vdd, work, acc, forces, end_weight)
    else:
        _solve_block(v, vd, p, nonlinear, vdd, work, acc, forces, end_weight)


@njit(cache=True, inline="always")
def _rigid_solve(p, acc, forces, B):
    """``coupler_solve`` of a rigid coupler (n = 0, a rigid linkage's): its joint forces
    from its moment about A and its balance, with the condition at its second pin."""
    for c in range(B):
        Fy = rigid_coupler_Fy(p, acc, c)
        rigid_coupler_forces(p, acc, c, acc[5, c] + acc[6, c] * Fy, Fy, forces)


@njit(cache=True, inline="always")
def rigid_coupler_Fy(p, acc, c):
    """F_y at the second pin of a rigid coupler from its moment about its first pin A:
    (M3 (L3/2) aA_y + I_A alpha3)/L3 (``docs/model.md``, Section 14).

    Parameters
    ----------
    p : ndarray, shape (B, N_CONSTANTS)
        The coupler's constants: M3 in ``P_M``, I_A in ``P_EI``, L3 (``kernel_constants``
        of a rigid coupler).
    acc : ndarray, shape (N_ACC, B)
        Rows 0-6 as ``coupler_solve``'s: aA_y [m/s^2] and alpha3 [rad/s^2] are read.
    c : int
        The case.

    Returns
    -------
    float
        F_y [N], in the coupler's frame.
    """
    return 0.5 * p[c, P_M] * acc[1, c] + p[c, P_EI] * acc[3, c] / p[c, P_L3]


@njit(cache=True, inline="always")
def rigid_coupler_forces(p, acc, c, Fx, Fy, forces):
    """A rigid coupler's joint forces in its frame: F43 = (Fx, Fy) at its second pin,
    F23 = M3 aG - F43 at A, aG = aA + alpha3 (L3/2) j3 - omega3^2 (L3/2) i3.

    Parameters
    ----------
    p : ndarray, shape (B, N_CONSTANTS)
        The coupler's constants, as ``rigid_coupler_Fy``.
    acc : ndarray, shape (N_ACC, B)
        Rows 0-3 as ``coupler_solve``'s (aA_x, aA_y, omega3^2, alpha3).
    c : int
        The case.
    Fx, Fy : float
        The force on the coupler at its second pin, in its frame [N].
    forces : ndarray, shape (B, >= 4)
        Output: row c gets (F23_x, F23_y, F43_x, F43_y) [N].
    """
    half = 0.5 * p[c, P_L3]
    forces[c, 0] = p[c, P_M] * (acc[0, c] - acc[2, c] * half) - Fx
    forces[c, 1] = p[c, P_M] * (acc[1, c] + acc[3, c] * half) - Fy
    forces[c, 2] = Fx
    forces[c, 3] = Fy


@njit(cache=True, inline="always")
def solve_one(v, vd, p, nonlinear, vdd, work, acc, forces):
    """``coupler_solve`` for a block of one with a constant model: for a caller that
    inlines each link's solve (the elastic four-bar's single case), which saves it a
    call's passing of seven arrays, field by field (``eom``, "Calls").

    Parameters
    ----------
    v, vd : ndarray, shape (n, 1)
        The link's deflections [m] and rates [m/s].
    p : ndarray, shape (1, N_CONSTANTS)
        The link's constants, as ``coupler_solve``.
    nonlinear : bool
        True (all terms) or False (linearised), a constant at the call site.
    vdd, work, acc, forces : ndarray
        As ``coupler_solve``, for one case.
    """
    inverses(p, acc, 1)
    _solve_one(v, vd, p, nonlinear, vdd, work, acc, forces, end_weight_of(v.shape[0]))


@njit(cache=True, inline="always")
def inverses(p, acc, B):
    """The rows ``A_INV2L``, ``A_INV_M``, ``A_INV_L3`` of ``acc``: 1/(2l), 1/m, 1/L3.

    ``foreshortening``'s pass 1 calls it too (one loop of three rows: it vectorises).

    Parameters
    ----------
    p : ndarray, shape (B, N_CONSTANTS)
        Constants of each case (l, m, L3 are read) [SI].
    acc : ndarray, shape (>= N_ACC, B)
        Per-case scratch; the three rows are written [1/m, 1/kg, 1/m].
    B : int
        Cases in the block.
    """
    for c in range(B):
        acc[A_INV2L, c] = 0.5 / p[c, P_L]
        acc[A_INV_M, c] = 1.0 / p[c, P_M]
        acc[A_INV_L3, c] = 1.0 / p[c, P_L3]


@njit(cache=True, inline="always")
def end_weight_of(n):
    """1/W_i over 1/(2l) at the end masses of n: 1/(1.5 l) at each, 1/l for a single mass.

    Parameters
    ----------
    n : int
        Masses of the link.

    Returns
    -------
    float
        4/3, or 2 for a single mass [1].
    """
    return 2.0 if n == 1 else 4.0 / 3.0


@njit(cache=True, inline="always")
def _solve_one(v, vd, p, nonlinear, vdd, work, acc, forces, end_weight):
    """``coupler_solve`` for a block of one: the station functions in scalar loops."""
    n = v.shape[0]
    m = p[0, P_M]
    l = p[0, P_L]
    EI = p[0, P_EI]
    aAx, aAy, w33, alpha3, omega3, fx, tan3 = (
        acc[0, 0],
        acc[1, 0],
        acc[2, 0],
        acc[3, 0],
        acc[4, 0],
        acc[5, 0],
        acc[6, 0],
    )
    inv2l = acc[A_INV2L, 0]
    inv_m = acc[A_INV_M, 0]
    inv_L3 = acc[A_INV_L3, 0]
    s_dx = 0.0
    s_dxv = 0.0
    P = 0.0
    for j in range(n):
        vj = v[j, 0]
        dv, s_dx, s_dxv, P = _axial_station(
            j, l, m, aAx, w33, alpha3, omega3, vj, vd[j, 0], nonlinear, s_dx, s_dxv, P
        )
        work[0, j, 0] = dv
    # z = T v and T r formed in the loops that use them (rows 3 and 4 of work unused;
    # no views of the arrays: each would cost a reference count).
    s_vd = 0.0
    s_d = 0.0
    for i in range(n):
        inv_w = (end_weight if (i == 0 or i == n - 1) else 1.0) * inv2l
        vi = v[i, 0]
        zi = t_station(v[max(i - 1, 0), 0], vi, v[min(i + 1, n - 1), 0], i, n, inv2l)
        work[1, i, 0] = zi
        work[2, i, 0], s_vd, s_d = _moment_station(
            i, l, vi, work[0, i, 0], zi, inv_w, EI, fx, tan3, inv_L3, s_dxv, P, nonlinear,
            s_vd, s_d,
        )  # fmt: skip
    cc = 0.0
    if nonlinear:
        g = _gain(tan3, l, work[2, n - 1, 0], v[n - 1, 0])
    else:
        g = 0.0
        for j in range(n):
            g = _rigid_moment_station(j, l, aAy, alpha3, g)
        cc = tan3 * inv_L3
    s_w = 0.0
    s_xw = 0.0
    for i in range(n):
        tri = t_station(
            work[2, max(i - 1, 0), 0], work[2, i, 0], work[2, min(i + 1, n - 1), 0], i, n, inv2l
        )
        _, vdd[i, 0], s_w, s_xw = _transverse_station(
            i, l, tri, work[1, i, 0], v[i, 0], g, cc, inv_m, nonlinear, aAy, alpha3, w33,
            s_w, s_xw,
        )  # fmt: skip
    forces[0, 0], forces[0, 1], forces[0, 2], forces[0, 3] = _joint_forces(
        m, s_w, s_xw, P, inv_L3, fx, tan3, s_dx
    )
    # The sums, where the block's loops leave them.
    acc[7, 0], acc[8, 0], acc[9, 0], acc[10, 0], acc[11, 0] = s_dx, s_dxv, P, s_vd, s_d
    acc[12, 0], acc[13, 0], acc[14, 0] = g, s_w, s_xw


@njit(cache=True, inline="always")
def _solve_block(v, vd, p, nonlinear, vdd, work, acc, forces, end_weight):
    """``coupler_solve`` for a block: the station functions, cases innermost, the sums in
    rows of ``acc``: 7 sum D_x, 8 sum of the D_x that multiply v, 9 P = sum v D_x, 10, 11
    prefix sums, 12 Sherman-Morrison gain or S0, 13 sum w, 14 sum x w."""
    n = v.shape[0]
    B = v.shape[1]
    for c in range(B):
        for k in range(7, 15):
            acc[k, c] = 0.0
    for j in range(n):
        for c in range(B):
            work[0, j, c], acc[7, c], acc[8, c], acc[9, c] = _axial_station(
                j, p[c, P_L], p[c, P_M], acc[0, c], acc[2, c], acc[3, c], acc[4, c],
                v[j, c], vd[j, c], nonlinear, acc[7, c], acc[8, c], acc[9, c],
            )  # fmt: skip
            work[4, j, c] = v[j, c]
    apply_T(work, 4, 1, acc, A_INV2L, n)
    for i in range(n):
        w_factor = end_weight if (i == 0 or i == n - 1) else 1.0
        for c in range(B):
            work[2, i, c], acc[10, c], acc[11, c] = _moment_station(
                i, p[c, P_L], v[i, c], work[0, i, c], work[1, i, c],
                w_factor * acc[A_INV2L, c], p[c, P_EI], acc[5, c], acc[6, c],
                acc[A_INV_L3, c], acc[8, c], acc[9, c], nonlinear, acc[10, c], acc[11, c],
            )  # fmt: skip
    apply_T(work, 2, 3, acc, A_INV2L, n)
    if nonlinear:
        for c in range(B):
            acc[12, c] = _gain(acc[6, c], p[c, P_L], work[2, n - 1, c], v[n - 1, c])
    else:
        for j in range(n):
            for c in range(B):
                acc[12, c] = _rigid_moment_station(j, p[c, P_L], acc[1, c], acc[3, c], acc[12, c])
    for i in range(n):
        for c in range(B):
            work[3, i, c], vdd[i, c], acc[13, c], acc[14, c] = _transverse_station(
                i, p[c, P_L], work[3, i, c], work[1, i, c], v[i, c], acc[12, c],
                acc[6, c] * acc[A_INV_L3, c], acc[A_INV_M, c], nonlinear, acc[1, c],
                acc[3, c], acc[2, c], acc[13, c], acc[14, c],
            )  # fmt: skip
    for c in range(B):
        forces[c, 0], forces[c, 1], forces[c, 2], forces[c, 3] = _joint_forces(
            p[c, P_M], acc[13, c], acc[14, c], acc[9, c], acc[A_INV_L3, c], acc[5, c],
            acc[6, c], acc[7, c],
        )  # fmt: skip


@njit(cache=True, _nrt=False, inline="always")
def bending_moments(work, p, acc, out):
    """Bending moments M_i = EI (d2v/dx2)_i, sagging positive (2.82).

    Parameters
    ----------
    work, acc : ndarray, shapes (N_WORK, >= n, B) and (N_ACC, B)
        The scratch of the ``coupler_response`` call that holds z = T v in ``work[1]``
        [1/m] and 1/(2l) in ``acc[A_INV2L]`` [1/m].
    p : ndarray, shape (B, N_CONSTANTS)
        Constants of each case.
    out : ndarray, shape (n, B)
        Output: M_i of each case [N m].
    """
    n = out.shape[0]
    end_weight = end_weight_of(n)
    for i in range(n):
        w_factor = end_weight if (i == 0 or i == n - 1) else 1.0
        for c in range(work.shape[2]):
            out[i, c] = -p[c, P_EI] * work[1, i, c] * w_factor * acc[A_INV2L, c]


@njit(cache=True, _nrt=False, inline="always")
def summarise(v, forces, p, c, last, summary, moments):
    """Fold the state at the start of a step into case c's summary (peaks, RMS sums).

    Parameters
    ----------
    v : ndarray, shape (n, B)
        Deflections [m].
    forces : ndarray, shape (B, 4)
        Joint forces of the same evaluation [N].
    p : ndarray, shape (B, N_CONSTANTS)
        Constants of each case.
    c : int
        The case.
    last : bool
        Whether the step lies in the last revolution (the RMS window).
    summary : ndarray, shape (B, N_SUMMARY)
        Running summary (``flexmech.core.layout``); the RMS column holds the sum of
        squares and the force columns squared magnitudes until ``finish_summary``.
    moments : ndarray, shape (n, B)
        Bending moments of the same evaluation [N m].
    """
    if v.shape[0] > 0:  # a rigid coupler (a rigid linkage's): its columns stay 0
        summarise_link(v, p[c, P_SIGMA], c, last, summary, moments, S_PEAK_MID)
    summarise_forces(forces, c, summary)


@njit(cache=True, _nrt=False, inline="always")
def summarise_forces(forces, c, summary):
    """Fold the squared magnitudes of the joint forces at A and B into case c's summary.

    Parameters
    ----------
    forces : ndarray, shape (B, >= 4)
        Joint forces on the coupler at A, then at B, in its frame [N].
    c : int
        The case.
    summary : ndarray, shape (B, N_SUMMARY)
        Running summary, updated in place (``S_PEAK_FA``, ``S_PEAK_FB``: squares until
        ``finish_summary``).
    """
    summary[c, S_PEAK_FA] = max(summary[c, S_PEAK_FA], forces[c, 0] ** 2 + forces[c, 1] ** 2)
    summary[c, S_PEAK_FB] = max(summary[c, S_PEAK_FB], forces[c, 2] ** 2 + forces[c, 3] ** 2)


@njit(cache=True, _nrt=False)
def finish_summary(summary, c, rms_samples):
    """Turn case c's running sums into the RMS and the peak force magnitudes.

    Parameters
    ----------
    summary : ndarray, shape (B, N_SUMMARY)
        Running summary of ``summarise``, finished in place: the RMS column becomes the
        RMS of the midpoint deflection [m], the force columns the peak magnitudes [N].
    c : int
        The case (row of ``summary``).
    rms_samples : int
        Number of samples summed into the RMS column (>= 1).
    """
    finish_link(summary, c, rms_samples, S_PEAK_MID)
    summary[c, S_PEAK_FA] = math.sqrt(summary[c, S_PEAK_FA])
    summary[c, S_PEAK_FB] = math.sqrt(summary[c, S_PEAK_FB])
