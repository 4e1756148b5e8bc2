"""The foreshortening model of the lumped coupler: the chord shortens as the coupler bends.

The model (``docs/model.md``, Section 10; its dense reference is
``flexmech.verification.foreshortening``): the deflection v is piecewise linear through
the nodes 0, x_1..x_n, L3 of 2.82 (spacings h = l, 2l, ..., 2l, l; slopes s_k, v = 0 at
both pins), the coupler is inextensible, so mass i sits at X_i = x_i - u_i along the
chord, u_i = 1/2 sum_{k<i} h_k s_k^2, and the chord between the pins is c = L3 - delta,
delta = 1/2 sum_k h_k s_k^2 over every segment. The loop closes with c, so theta3,
omega3 and alpha3 carry dc/dt = -ddelta/dt and d2c/dt2 = -d2delta/dt2; the accelerations
of the masses carry -d2u_i/dt2 (axial) and -2 omega3 du_i/dt (Coriolis); the slider sits
at B = (c, 0); every moment arm is a deformed position. The curvature stays the
difference 2.82 on the material spacing.

The accelerations d2v/dt2 enter linearly and, through d2u/dt2 and d2delta/dt2, every
mass's axial force: they are solved exactly, in O(n), by marching the moment balance
from A (``response``). Same array protocol as ``coupler.coupler_response``: blocks of B
cases in lockstep, arrays (n, B) with cases innermost, constants in rows of ``p``, the
crank-angle terms from the tables of ``coupler.rigid_terms``; the joint forces and the
bending moments come out as there (``coupler.bending_moments``, ``coupler.summarise``).
Compiled without fastmath, for the reason given in ``coupler``.
"""

from __future__ import annotations

import math

from numba import njit

from ..arith import fma
from ..beam import t_row
from ..four_bar import kinematics as four_bar
from ..layout import FOUR_BAR, P_EI, P_L, P_L3, P_M, P_M4, P_OMEGA2
from .coupler import A_INV2L, A_INV_L3, A_INV_M, end_weight_of, inverses

#: Rows of the per-station scratch ``work`` (N_WORK, n, B). Row 1 holds z = T v, as in
#: ``coupler_response``, for ``coupler.bending_moments``; row 0 is not used, and rows 2
#: and 4 are spent before the damping, which reuses rows 0, 2 and 4. Per mass i
#: (0-based): W_X its chord coordinate X_i [m], W_DU du_i/dt [m/s], W_EL h ds/dt^2 of
#: the segment left of it [m/s^2], W_SL that segment's slope [1], W_NU and W_MU the
#: slope Dv/DX [1] and DM/DX [N] of the segment right of it, W_G 1/(1 + nu s) [1].
W_Z, W_X, W_DU, W_EL, W_SL, W_NU, W_MU, W_G = range(1, 9)
#: Two rows from W_LANES: the march's d2v_i/dt2 per unit A_0 and per unit d2delta/dt2
#: (``march``'s ``lanes``).
W_LANES = 9
N_WORK = W_LANES + 2

#: Rows of the per-case scratch ``acc`` (N_ACC, B); 15-17 hold 1/(2l), 1/m and 1/L3 as
#: in ``coupler`` (``A_INV2L``, ``A_INV_M``, ``A_INV_L3``: the damping and the bending
#: moments read them). The chord-frame terms: aA_x, aA_y [m/s^2], omega3^2 [1/s^2],
#: alpha3 at d2delta/dt2 = 0 [rad/s^2], omega3 [rad/s], F43_X sec theta3 at
#: d2delta/dt2 = 0 [N], tan theta3 [1], kappa = d alpha3/d d2delta [rad/m], k_F =
#: d(F43_X sec theta3)/d d2delta = M4 sec^2 theta3 [kg].
R_AX, R_AY, R_W3SQ, R_AL3, R_OM3, R_FSEC, R_TAN, R_KAPPA, R_KF = range(9)
#: Running sums of pass 1 (u, then delta [m]; du/dt, then ddelta/dt [m/s]), the two
#: end segments (nu, DM/DX of the segment at A; slope and h ds/dt^2 of the one at B).
R_U, R_DU, R_NU0, R_MU0, R_SN, R_EN = 9, 10, 11, 12, 13, 14
#: The march's solution: A_0 = F23_x [N] and d2delta/dt2 [m/s^2], two rows from R_MARCH.
R_MARCH = 18
#: Rows of the march's state per case (12 rows of ``acc`` from ``R_STATE``): three lanes (the value,
#: per unit A_0, per unit d2delta/dt2) of four rows each, in steps of 4 from ``L_A``: the
#: axial and transverse resultants A, S [N], d2u/dt2 and d2v/dt2 of the last mass
#: [m/s^2] (per unit: per N, per m/s^2).
L_A, L_S, L_U, L_W = 0, 1, 2, 3
#: Rows of ``acc`` with m [kg] and 2 omega3 [rad/s], so that the march reads rows only.
L_M = R_MARCH + 2
#: Two rows more, that only the four-bar's chord terms use (``T4_*``), then the march's
#: state.
R_STATE = L_M + 4
N_ACC = R_STATE + 12
#: Rows of ``acc`` that hold, before the rows they share are written, l [m] and EI
#: [N m^2] (pass 1), and omega2 [rad/s], L3 [m] and M4 [kg] (``_chord_terms``): loops
#: over the cases that read rows only vectorise, ``p``'s columns are strided.
T_L, T_EI = R_AX, R_AY
T_OMEGA2, T_L3, T_M4 = R_MARCH, R_MARCH + 1, L_M
#: The four-bar's (``_four_bar_chord_terms``): its table's columns R_OM4, R_S34 in rows 7
#: and 8, R_C34, R_G4, R_K and omega2, L3, M4 from ``R_MARCH`` on.
T4_C34, T4_G4, T4_K, T4_OMEGA2, T4_L3, T4_M4 = range(R_MARCH, R_MARCH + 6)


@njit(cache=True, error_model="numpy", inline="always")
def _four_bar_chord_terms(rigid_tables, table_of_case, row, p, acc, B):
    """``_chord_terms`` of the four-bar with a rigid rocker (``four_bar.chord_terms``).

    As ``_chord_terms``, the table's terms and the constants are gathered into rows first,
    so that the loop that computes reads and writes rows only, and vectorises."""
    for c in range(B):
        t = table_of_case[c]
        for k in range(7):
            acc[k, c] = rigid_tables[t, row, k]
        acc[7, c] = rigid_tables[t, row, four_bar.R_OM4]
        acc[8, c] = rigid_tables[t, row, four_bar.R_S34]
        acc[T4_C34, c] = rigid_tables[t, row, four_bar.R_C34]
        acc[T4_G4, c] = rigid_tables[t, row, four_bar.R_G4]
        acc[T4_K, c] = rigid_tables[t, row, four_bar.R_K]
        acc[T4_OMEGA2, c] = p[c, P_OMEGA2]
        acc[T4_L3, c] = p[c, P_L3]
        acc[T4_M4, c] = p[c, P_M4]
    # The nine terms unpacked and stored one by one: a loop over the returned tuple
    # indexes it at run time, and the loop over the cases stays scalar (``docs/model.md``,
    # Section 10, cost).
    for c in range(B):
        aAx, aAy, w33, al3, om3, fsec, tan3, kappa, k_f = four_bar.chord_terms(
            acc[0, c], acc[1, c], acc[2, c], acc[3, c], acc[4, c], acc[5, c], acc[6, c],
            acc[7, c], acc[8, c], acc[T4_C34, c], acc[T4_G4, c], acc[T4_K, c], acc[R_U, c],
            acc[R_DU, c], acc[T4_L3, c], acc[T4_OMEGA2, c], acc[T4_M4, c],
        )  # fmt: skip
        acc[R_AX, c], acc[R_AY, c], acc[R_W3SQ, c], acc[R_AL3, c] = aAx, aAy, w33, al3
        acc[R_OM3, c], acc[R_FSEC, c], acc[R_TAN, c] = om3, fsec, tan3
        acc[R_KAPPA, c], acc[R_KF, c] = kappa, k_f


@njit(cache=True, error_model="numpy", inline="always")
def _chord_terms(rigid_tables, table_of_case, row, p, acc, B):
    """The crank-angle terms of each case on the chord c = L3 - delta, into acc rows 0-8.

    From the rigid terms of the table (``coupler.rigid_terms``, on the chord L3) and the
    case's delta, ddelta/dt (rows ``R_U``, ``R_DU``). Written as the rigid terms plus
    corrections that vanish with delta and its rate, so that a coupler at rest gets the
    numbers of ``coupler.case_rigid`` bit for bit; d2delta/dt2, still unknown, enters
    alpha3 and the slider force linearly, through the rows ``R_KAPPA`` and ``R_KF``.

    Parameters
    ----------
    rigid_tables : ndarray, shape (tables, rows, N_RIGID)
        Tables of ``coupler.rigid_terms`` [scaled units, see there].
    table_of_case : ndarray of int64, shape (B,)
        The table of each case.
    row : int
        The row of the tables to read.
    p : ndarray, shape (B, N_CONSTANTS)
        Constants of each case: omega2, L3 and M4 are read.
    acc : ndarray, shape (N_ACC, B)
        Per-case scratch: delta [m] and ddelta/dt [m/s] are read from the rows ``R_U``
        and ``R_DU``; the rows ``R_AX`` .. ``R_KF`` are written (units at ``R_AX``), and
        the rows ``T_OMEGA2``, ``T_L3``, ``T_M4`` overwritten.
    """
    # The table's terms (into rows 0-6, which the results replace) and the constants
    # gathered first, so that the loop that computes reads rows only and vectorises.
    for c in range(B):
        t = table_of_case[c]
        for k in range(8):
            acc[k, c] = rigid_tables[t, row, k]
        acc[T_OMEGA2, c] = p[c, P_OMEGA2]
        acc[T_L3, c] = p[c, P_L3]
        acc[T_M4, c] = p[c, P_M4]
    for c in range(B):
        aAx_r = acc[0, c]
        aAy_r = acc[1, c]
        w33_r = acc[2, c]
        al3_r = acc[3, c]
        om3_r = acc[4, c]
        fsec_r = acc[5, c]
        tan3_r = acc[6, c]
        # The rigid coupler's direction (cos theta3 > 0, from the table: a square root and
        # a division fewer a case than from its tangent).
        c3_r = acc[7, c]
        s3_r = tan3_r * c3_r
        om = acc[T_OMEGA2, c]
        w2 = om * om
        L3 = acc[T_L3, c]
        M4 = acc[T_M4, c]
        a = L3 * w2
        delta = acc[R_U, c]
        ddelta = acc[R_DU, c]
        chord = L3 - delta
        # c cos theta3 from sin theta3 = s3_r L3/c, without a quotient: its square root can
        # start before the one division, whose reciprocal rcp gives every quotient below.
        s3L = s3_r * L3
        Y = math.sqrt((chord - s3L) * (chord + s3L))
        E = Y + c3_r * chord
        rcp = 1.0 / ((chord * om) * (Y * E))
        inv_cw = Y * E * rcp  # 1/(c omega2)
        q = delta * (om * inv_cw)  # delta/c
        rho = 1.0 + q  # L3/c
        s3 = s3_r + s3_r * q
        # cos theta3 as c3_r plus a difference that vanishes at delta = 0 (so that it is
        # exactly c3_r there): Y/c - c3_r = -s3_r^2 delta (c + L3)/(c E).
        dc = -(delta * (s3_r * s3_r)) * (chord + L3) * (om * Y * rcp)
        c3 = c3_r + dc
        # The quotients that must be exact at delta = 0 as 1 plus a term that vanishes
        # there: rho = L3/c = 1 + q, c3_r/c3 = 1 - dc/c3, c/L3 = 1 - delta/L3.
        inv_c3 = chord * (chord * om * E * rcp)  # c/Y
        # The chord frame is the rigid one turned by phi = theta3 - theta3_r: sin phi =
        # s3 c3_r - c3 s3_r, 1 - cos phi = -(c3_r dc + s3_r^2 q) (c3_r^2 + s3_r^2 = 1; the
        # two terms cancel to O(q^2), their rounding O(q), far below the terms it turns).
        sphi = s3_r * (q * c3_r - dc)
        omc = -(c3_r * dc + s3_r * (s3_r * q))
        acc[R_AX, c] = (aAx_r + (aAy_r * sphi - aAx_r * omc)) * a
        acc[R_AY, c] = (aAy_r - (aAx_r * sphi + aAy_r * omc)) * a
        # Loop closure L2 sin theta2 + c sin theta3 = 0, differentiated once and twice, in
        # units of omega2: omega3 = -(lam rho cos theta2 + d1 sin theta3)/cos theta3 with
        # d1 = (dc/dt)/(c omega2), and lam cos theta2 = -om3_r c3_r.
        cr = 1.0 - dc * inv_c3  # c3_r/c3
        d1 = -ddelta * inv_cw
        om3 = om3_r * (rho * cr) - (d1 * s3) * inv_c3
        w33 = om3 * om3
        # alpha3 (c cos theta3) = L2 omega2^2 sin theta2 + c omega3^2 sin theta3
        # - 2 (dc/dt) omega3 cos theta3 - (d2c/dt2) sin theta3, with the rigid
        # lam sin theta2 = al3_r c3_r - w33_r s3_r; the d2c/dt2 term goes to kappa.
        al3 = (rho * al3_r) * cr + (
            (w33 * s3 - (rho * w33_r) * s3_r) - 2.0 * d1 * om3 * c3
        ) * inv_c3
        acc[R_OM3, c] = om3 * om
        acc[R_W3SQ, c] = w33 * w2
        acc[R_AL3, c] = al3 * w2
        acc[R_KAPPA, c] = (s3 * inv_c3) * (inv_cw * om)
        acc[R_TAN, c] = tan3_r * ((1.0 + q) * cr)  # s3/c3, the table's at delta = 0
        # The slider at B = (c, 0): F43_X = M4 (L2 omega2^2 cos theta2 + c omega3^2 cos
        # theta3 + c alpha3 sin theta3 + 2 (dc/dt) omega3 sin theta3 - (d2c/dt2) cos theta3)
        # = M4 (F0 + d2delta/dt2 / cos theta3); F0 as the rigid FX plus its change dF;
        # (dc/dt)/(L3 omega2) = d1 c/L3 = d1/rho.
        sigma = 1.0 - delta * acc[A_INV_L3, c]  # c/L3
        cd = d1 * sigma
        dF = sigma * (w33 * c3 + al3 * s3) - (w33_r * c3_r + al3_r * s3_r) + 2.0 * cd * om3 * s3
        acc[R_FSEC, c] = (fsec_r * cr + dF * inv_c3) * M4 * a
        acc[R_KF, c] = M4 * (inv_c3 * inv_c3)


#: Blocks of at least this many cases march lane by lane over the cases (vectorised);
#: smaller ones a case at a time, the three lanes together (fewer passes over memory).
VECTOR_BLOCK = 8


@njit(cache=True, inline="always")
def _lane(A, S, U, W, m, inv_m, s, nu, g, mu, el, Q, R, moment, load):
    """One mass of one lane of the march: its d2v_i/dt2 and the lane's new (A, S, U, W).

    With P = d2u_{i-1} + h ds^2 - s d2v_{i-1} (the part of d2u_i/dt2 known before d2v_i),
    A' = A_{i-1} + Q_i + m P (Q_i = -m a_xi without d2u_i) and R_i = a_yi - d2v_i:
    S_i = DM_i/DX_i + nu_i A_i, A_i = A' + m s d2v_i and S_i = S_{i-1} - m (R_i + d2v_i)
    give d2v_i = g_i ((S_{i-1} - DM_i/DX_i - nu_i A') / m - R_i), g_i = 1/(1 + nu_i s).
    The lanes per unit A_0 and per unit d2delta/dt2 are the same step with DM/DX, h ds^2,
    Q and R replaced by their parts in A_0 (none) and in d2delta/dt2 (m kappa v_i in Q,
    kappa X_i in R: alpha3 = alpha3(0) + kappa d2delta). ``moment`` and ``load``
    (constants at each call) say whether the lane has DM/DX and h ds^2, and Q and R: the
    terms a lane lacks are left out, not added as zeros (which the compiler may not drop,
    as x + 0 is not x for x = -0), the same numbers but for the sign of a zero.
    The products that vanish at rest (of s, nu, P: zero there) are fused (``arith.fma``):
    on the chain from one mass's d2v to the next one's (P, A', T) three multiply-add pairs
    become three operations, and at rest every number is still the thesis kernel's.
    """
    P = fma(-s, W, (U + el) if moment else U)
    Ap = fma(m, P, (A + Q) if load else A)
    T = fma(-nu, Ap, (S - mu) if moment else S)
    W = g * ((T * inv_m - R) if load else T * inv_m)
    U = fma(s, W, P)
    A = fma(m * s, W, Ap)
    return A, (fma(nu, A, mu) if moment else nu * A), U, W


@njit(cache=True, inline="always")
def _lane_in_rows(state, k, i, c, work, acc, mu, el, Q, R, moment, load):
    """``_lane`` at mass i of case c on the lane held in rows k..k+3 of ``state``, which it
    updates; returns the lane's d2v_i/dt2."""
    A, S, U, W = _lane(
        state[k, c], state[k + 1, c], state[k + 2, c], state[k + 3, c], acc[L_M, c],
        acc[A_INV_M, c], work[W_SL, i, c], work[W_NU, i, c], work[W_G, i, c], mu, el, Q, R,
        moment, load,
    )  # fmt: skip
    state[k, c], state[k + 1, c], state[k + 2, c], state[k + 3, c] = A, S, U, W
    return W


@njit(cache=True, inline="always")
def _loads(i, c, v, vd, work, acc):
    """``_loads_at`` of mass i, case c, from the rows of the block's scratch."""
    return _loads_at(
        v[i, c], vd[i, c], work[W_X, i, c], work[W_DU, i, c], acc[L_M, c], acc[R_AX, c],
        acc[R_AY, c], acc[R_AL3, c], acc[R_W3SQ, c], acc[L_M + 1, c], acc[R_KAPPA, c],
    )  # fmt: skip


@njit(cache=True, inline="always")
def _loads_at(vi, vdi, X, du, m, aAx, aAy, al3, w3sq, om3_2, kappa):
    """Q_i and R_i of the value lane, and the d2delta/dt2 lane's, of a mass with
    deflection vi, rate vdi, chord coordinate X and du/dt, in its case's chord frame
    (the products of vi, vdi and du fused: zero at rest)."""
    Q = -m * fma(-om3_2, vdi, fma(-al3, vi, aAx) - w3sq * X)
    R = fma(-om3_2, du, fma(-w3sq, vi, aAy + al3 * X))
    return Q, R, (m * kappa) * vi, kappa * X


@njit(cache=True, inline="always")
def _march_start(acc, state, B):
    """The march's state at A: S_0 = M_1/DX_0 + nu_0 A_0, A_0 = 1 in its own lane."""
    # Row by row: a row is contiguous, a case's twelve rows are B apart (scalar stores).
    for k in range(12):
        for c in range(B):
            state[k, c] = 0.0
    for c in range(B):
        state[L_S, c] = acc[R_MU0, c]
        state[L_A + 4, c] = 1.0
        state[L_S + 4, c] = acc[R_NU0, c]


@njit(cache=True, inline="always")
def _march_cases(v, vd, work, acc, state, vdd, lanes, B):
    """The march a case at a time, its three lanes together in registers, and the case's
    constants too (read from rows of ``acc`` in the loop, they would be reloaded at every
    mass: the stores to ``vdd`` and ``lanes`` might alias them).

    Parameters as ``_march_lanes``.
    """
    n = v.shape[0]
    for c in range(B):
        m, inv_m, aAx, aAy = acc[L_M, c], acc[A_INV_M, c], acc[R_AX, c], acc[R_AY, c]
        al3, w3sq, om3_2, kappa = acc[R_AL3, c], acc[R_W3SQ, c], acc[L_M + 1, c], acc[R_KAPPA, c]
        # The state at A, as ``_march_start`` writes it (without its loops: a block of one
        # whose width is not a constant, as each link's of ``four_bar.elastic``, would run
        # them all).
        A, S, U, W = 0.0, acc[R_MU0, c], 0.0, 0.0
        A_a, S_a, U_a, W_a = 1.0, acc[R_NU0, c], 0.0, 0.0
        A_d, S_d, U_d, W_d = 0.0, 0.0, 0.0, 0.0
        for i in range(n):
            s = work[W_SL, i, c]
            nu = work[W_NU, i, c]
            g = work[W_G, i, c]
            Q, R, Q_d, R_d = _loads_at(
                v[i, c], vd[i, c], work[W_X, i, c], work[W_DU, i, c], m, aAx, aAy, al3, w3sq,
                om3_2, kappa,
            )  # fmt: skip
            A, S, U, W = _lane(
                A, S, U, W, m, inv_m, s, nu, g, work[W_MU, i, c], work[W_EL, i, c], Q, R,
                True, True,
            )  # fmt: skip
            A_a, S_a, U_a, W_a = _lane(
                A_a, S_a, U_a, W_a, m, inv_m, s, nu, g, 0.0, 0.0, 0.0, 0.0, False, False
            )
            A_d, S_d, U_d, W_d = _lane(
                A_d, S_d, U_d, W_d, m, inv_m, s, nu, g, 0.0, 0.0, Q_d, R_d, False, True
            )
            vdd[i, c] = W
            lanes[0, i, c] = W_a
            lanes[1, i, c] = W_d
        state[0, c], state[1, c], state[2, c], state[3, c] = A, S, U, W
        state[4, c], state[5, c], state[6, c], state[7, c] = A_a, S_a, U_a, W_a
        state[8, c], state[9, c], state[10, c], state[11, c] = A_d, S_d, U_d, W_d


@njit(cache=True, inline="always")
def _march_lanes(v, vd, work, acc, state, vdd, lanes, B):
    """The march lane by lane, the cases innermost (it vectorises over a block).

    Parameters
    ----------
    v, vd : ndarray, shape (n, B)
        Deflections [m] and rates [m/s].
    work, acc : ndarray
        The scratch of ``response`` after its first pass (rows ``W_*``, ``R_*``, ``L_M``).
    state : ndarray, shape (12, B)
        Output: the lanes' (A, S, d2u, d2v) at the last mass (rows ``L_*``).
    vdd : ndarray, shape (n, B)
        Output: d2v_i/dt2 of the value lane [m/s^2].
    lanes : ndarray, shape (2, n, B)
        Output: d2v_i/dt2 per unit A_0 [m/s^2/N] and per unit d2delta/dt2 [1].
    B : int
        Cases in the block (a constant where ``response`` calls with one case).
    """
    n = v.shape[0]
    _march_start(acc, state, B)
    # One loop nest a lane, without branches inside (they vectorise); the lanes per unit
    # A_0 (rows 4-7) and per unit d2delta/dt2 (rows 8-11) as in ``_march_cases``.
    for i in range(n):
        for c in range(B):
            Q, R, _, _ = _loads(i, c, v, vd, work, acc)
            mu, el = work[W_MU, i, c], work[W_EL, i, c]
            vdd[i, c] = _lane_in_rows(state, 0, i, c, work, acc, mu, el, Q, R, True, True)
    for i in range(n):
        for c in range(B):
            lanes[0, i, c] = _lane_in_rows(
                state, 4, i, c, work, acc, 0.0, 0.0, 0.0, 0.0, False, False
            )
    for i in range(n):
        for c in range(B):
            _, _, Q_d, R_d = _loads(i, c, v, vd, work, acc)
            lanes[1, i, c] = _lane_in_rows(
                state, 8, i, c, work, acc, 0.0, 0.0, Q_d, R_d, False, True
            )


@njit(cache=True, inline="always")
def end_ddelta(state, acc, c):
    """d2u/dt2 at the far pin of case c's three lanes after the march (the value, per
    unit A_0, per unit of the third lane's unknown): the last mass's carried over the last
    segment (slope s_n, d2v = 0 at the pin), d2u_B = d2u_n + h ds_n^2 - s_n d2v_n; the
    chord's d2delta/dt2 must equal it.

    Parameters
    ----------
    state : ndarray, shape (12, B)
        The march's lanes at the last mass (``march``).
    acc : ndarray, shape (>= N_ACC, B)
        The scratch of pass 1: the last segment's slope and h ds^2 (rows ``R_SN``,
        ``R_EN``).
    c : int
        The case.

    Returns
    -------
    tuple of 3 floats
        d2u/dt2 at the far pin [m/s^2], its derivatives per unit A_0 [m/s^2/N] and per unit
        of the third lane's unknown.
    """
    sn = acc[R_SN, c]
    return (
        (state[L_U, c] + acc[R_EN, c]) - sn * state[L_W, c],
        state[L_U + 4, c] - sn * state[L_W + 4, c],
        state[L_U + 8, c] - sn * state[L_W + 8, c],
    )


@njit(cache=True, inline="always")
def march(v, vd, p, work, acc, state, vdd, lanes, B):
    """Pass 2 of ``response``, the march from the first pin (also each link's,
    ``four_bar.elastic``): a case at a time in small blocks, lane by lane in larger ones.

    Parameters
    ----------
    v, vd : ndarray, shape (n, B)
        Deflections [m] and rates [m/s].
    p : ndarray, shape (B, N_CONSTANTS)
        Constants of each case (its mass ``P_M`` is read).
    work, acc : ndarray
        The scratch after pass 1 (``pass1``) and the chord terms (rows ``R_AX`` ..
        ``R_OM3``, ``R_KAPPA``); the rows ``L_M``, ``L_M + 1`` are written.
    state, vdd, lanes : ndarray
        Outputs, as ``_march_lanes``.
    B : int
        Cases in the block.
    """
    for c in range(B):
        acc[L_M, c] = p[c, P_M]
        acc[L_M + 1, c] = 2.0 * acc[R_OM3, c]
    if B < VECTOR_BLOCK:
        _march_cases(v, vd, work, acc, state, vdd, lanes, B)
    else:
        _march_lanes(v, vd, work, acc, state, vdd, lanes, B)


@njit(cache=True, inline="always")
def _left_factors(i, n):
    """Pass 1's factors at mass i of n for the segment left of it: T's row at i
    (``t_row``), the left neighbour's factor in the slope (0 at the pin), the slope's
    factor in units of 1/(2l), the segment's length in units of l, and x_i/l."""
    a0, bm0, bp0 = t_row(i, n)
    cl, fl, hl = (0.0, 2.0, 1.0) if i == 0 else (1.0, 1.0, 2.0)
    return a0, bm0, bp0, cl, fl, hl, 2.0 * i + 1.0


@njit(cache=True, inline="always")
def _right_factors(i, n, end_weight):
    """Pass 1's factors at mass i of n for the segment right of it: 1/W over 1/(2l) at
    masses i and i + 1, and the segment's 1/h over 1/(2l)."""
    w0 = end_weight if (i == 0 or i == n - 1) else 1.0
    w1 = end_weight if i + 1 == n - 1 else 1.0
    return w0, w1, 2.0 if i == n - 1 else 1.0


@njit(cache=True, inline="always")
def _left_station(f, vm, v0, vp, vdm, vd0, u, du, inv2l, l):
    """Pass 1 at a mass, the segment left of it: its slope s and h ds/dt^2, the running
    u and du/dt, z = (T v)_i and the chord coordinate X = x_i - u (factors ``f`` of
    ``_left_factors``). Returns (z, s, X, u, du, h ds^2)."""
    z, sl, hu, hdu, el = _left_local(f, vm, v0, vp, vdm, vd0, inv2l, l)
    X, u, du = _running(f[6], l, u, du, hu, hdu)
    return z, sl, X, u, du, el


@njit(cache=True, inline="always")
def _running(xf, l, u, du, hu, hdu):
    """u and du/dt with a segment's increments added, and the chord coordinate X = x - u
    of the mass at x = xf l: (X, u, du/dt)."""
    u, du = u + hu, du + hdu
    return xf * l - u, u, du


@njit(cache=True, inline="always")
def _left_local(f, vm, v0, vp, vdm, vd0, inv2l, l):
    """``_left_station`` but the running sums: (z, s, h s^2/2, h s ds/dt, h ds/dt^2), the
    increments of u and du/dt last but one."""
    a0, bm0, bp0, cl, fl, hl, _ = f
    sl = (v0 - cl * vm) * (fl * inv2l)
    sd = (vd0 - cl * vdm) * (fl * inv2l)
    h = hl * l
    z = inv2l * (a0 * v0 - bm0 * vm - bp0 * vp)
    return z, sl, 0.5 * h * sl * sl, h * sl * sd, h * sd * sd


@njit(cache=True, inline="always")
def _right_station(f, z0, z1, sl, sr, inv2l, ei):
    """Pass 1 at a mass, the segment right of it: (nu, DM/DX, g) (``pass1``), from z =
    T v at the mass and the next (0 past the pin) and the slopes left and right of it
    (factors ``f`` of ``_right_factors``)."""
    w0, w1, inv_hr = f
    m0 = -ei * z0 * (w0 * inv2l)
    m1 = -ei * z1 * (w1 * inv2l)
    # One division for three quotients (they cost more than the rest of the loop): with
    # d = stretch + s_r s_l = stretch (1 + nu s_l), r = 1/(stretch d) gives 1/stretch =
    # d r and g = stretch/d = stretch^2 r (exactly 1 at rest).
    stretch = 1.0 - 0.5 * sr * sr
    d = stretch + sr * sl
    r = 1.0 / (stretch * d)
    return sr * (d * r), (m1 - m0) * (d * r) * (inv_hr * inv2l), stretch * (stretch * r)


@njit(cache=True, error_model="numpy", inline="always")
def _pin_a(work, acc, c, end_weight):
    """Pass 1's segment at the pin A of case c: its nu and DM/DX (rows ``R_NU0``,
    ``R_MU0``)."""
    l = acc[T_L, c]
    sl = work[W_SL, 0, c]
    # One division: r = 1/(l stretch), not 1/l to the bit at rest, multiplies zeros there.
    r = 1.0 / (l * (1.0 - 0.5 * sl * sl))
    acc[R_NU0, c] = sl * (l * r)
    m0 = -acc[T_EI, c] * work[W_Z, 0, c] * (end_weight * acc[A_INV2L, c])
    acc[R_MU0, c] = m0 * r


@njit(cache=True, error_model="numpy", inline="always")
def _pin_b(v, vd, acc, c):
    """Pass 1's segment at the pin B of case c: its slope and h ds/dt^2 (rows ``R_SN``,
    ``R_EN``)."""
    sdn = _last_slope(vd, acc, c)
    acc[R_SN, c] = _last_slope(v, acc, c)
    acc[R_EN, c] = acc[T_L, c] * sdn * sdn


@njit(cache=True, error_model="numpy", inline="always")
def _chord_sums(vd, acc, c, u, du):
    """delta and ddelta/dt of case c (rows ``R_U``, ``R_DU``), from the running u, du/dt
    at the last mass and the segment at B (``_pin_b``)."""
    l = acc[T_L, c]
    sn = acc[R_SN, c]
    acc[R_U, c] = u + 0.5 * l * sn * sn
    acc[R_DU, c] = du + l * sn * _last_slope(vd, acc, c)


@njit(cache=True, error_model="numpy", inline="always")
def pass1(v, vd, p, work, acc, state, B):
    """Pass 1 of ``response``: the deformed geometry and the moments, from A (also each
    link's, ``four_bar.elastic``).

    Per mass i: z_i = (T v)_i (row ``W_Z``, as the thesis kernel), the slope s_i and
    h ds_i^2 of the segment left of it (``W_SL``, ``W_EL``), its chord coordinate X_i =
    x_i - u_i and du_i/dt (``W_X``, ``W_DU``), u_i the running sum of h s^2 / 2 from A;
    for the segment right of it (chord length DX = h (1 - s^2/2)) its nu = Dv/DX =
    s/(1 - s^2/2) and DM/DX (``W_NU``, ``W_MU``; M_i = EI (K v)_i = -EI z_i / W_i, M = 0 at
    the pins), and g_i = 1/(1 + nu s_i) (``W_G``). Then the segments at the pins (rows
    ``R_NU0``, ``R_MU0`` at A, ``R_SN``, ``R_EN`` at B) and delta, ddelta/dt (``R_U``,
    ``R_DU``). The equations are the station functions (``_left_station``, and
    ``_right_station`` a mass late, as it needs the next mass's z and slope): a block runs
    them in loops over the cases that read rows of their own and have no branch, so that
    they vectorise; a block of one in loops over the masses (``_pass1_one``), its sums in
    registers (in a block's loops they live in rows of ``state``, which the compiler must
    reload at every mass), the same arithmetic: the same numbers.

    Parameters
    ----------
    v, vd : ndarray, shape (n, B)
        Deflections [m] and rates [m/s].
    p : ndarray, shape (B, N_CONSTANTS)
        Constants of each case.
    work, acc : ndarray
        The scratch of ``response``: the rows named above are written, and ``acc``'s
        ``A_INV2L``, ``A_INV_M``, ``A_INV_L3`` (and ``T_L``, ``T_EI``, spent here).
    state : ndarray, shape (>= 2, B)
        Scratch: the running u and du/dt in rows 0 and 1.
    B : int
        Cases in the block (a constant where ``response`` calls with one case).
    """
    n = v.shape[0]
    end_weight = end_weight_of(n)
    # The thesis kernel's loop of the three reciprocals, then the copies in a loop of their
    # own: in one loop, its seven rows kept it scalar (a division a case a row).
    inverses(p, acc, B)
    for c in range(B):
        acc[T_L, c] = p[c, P_L]
        acc[T_EI, c] = p[c, P_EI]
        state[0, c] = 0.0
        state[1, c] = 0.0
    if B == 1:
        _pass1_one(v, vd, work, acc, end_weight)
        return
    for i in range(n):
        # Neighbours past a pin are read at a clamped index with the factor 0.
        f = _left_factors(i, n)
        im, ip = max(i - 1, 0), min(i + 1, n - 1)
        # Two loops, each with few rows to write: more, and the vectoriser gives up on the
        # checks that the rows do not overlap. The second is the mass before's right
        # segment, which needs this mass's z and slope.
        for c in range(B):
            z, sl, X, u, du, el = _left_station(
                f, v[im, c], v[i, c], v[ip, c], vd[im, c], vd[i, c], state[0, c], state[1, c],
                acc[A_INV2L, c], acc[T_L, c],
            )  # fmt: skip
            state[0, c] = u
            state[1, c] = du
            work[W_Z, i, c] = z
            work[W_SL, i, c] = sl
            work[W_X, i, c] = X
            work[W_DU, i, c] = du
            work[W_EL, i, c] = el
        if i > 0:
            g = _right_factors(i - 1, n, end_weight)
            for c in range(B):
                _right_at(i - 1, g, work, c, acc[A_INV2L, c], acc[T_EI, c])
    g = _right_factors(n - 1, n, end_weight)
    for c in range(B):
        _last_right(g, v, work, acc, c, acc[A_INV2L, c], acc[T_EI, c])
    # Three loops, each writing two rows: with more, the vectoriser gives up (above).
    for c in range(B):
        _pin_a(work, acc, c, end_weight)
    for c in range(B):
        _pin_b(v, vd, acc, c)
    for c in range(B):
        _chord_sums(vd, acc, c, state[0, c], state[1, c])


@njit(cache=True, inline="always")
def _last_slope(v, acc, c):
    """The slope of the segment from the last mass to the pin B, case c [1] (of the
    rates ``vd``: its rate [1/s])."""
    return -v[v.shape[0] - 1, c] * (2.0 * acc[A_INV2L, c])


@njit(cache=True, error_model="numpy", inline="always")
def _pass1_one(v, vd, work, acc, end_weight):
    """``pass1``'s loops over the masses for a block of one: the terms of each mass alone
    first, then the running sums u, du/dt (two additions a mass, the only chain), then the
    right segments. The inner masses' loops, their factors constants (the branches that
    choose them per mass cost as much as the rest), have no chain: they vectorise over
    the masses. The same station functions as a block's: the same numbers."""
    n = v.shape[0]
    inv2l = acc[A_INV2L, 0]
    l = acc[T_L, 0]
    ei = acc[T_EI, 0]
    _left_one(0, _left_factors(0, n), 0, min(1, n - 1), v, vd, work, inv2l, l)
    for i in range(1, n - 1):
        f = (2.0, 1.0, 1.0, 1.0, 1.0, 2.0, 2.0 * i + 1.0)
        _left_one(i, f, i - 1, i + 1, v, vd, work, inv2l, l)
    if n > 1:
        _left_one(n - 1, _left_factors(n - 1, n), n - 2, n - 1, v, vd, work, inv2l, l)
    u = 0.0
    du = 0.0
    for i in range(n):
        work[W_X, i, 0], u, du = _running(
            2.0 * i + 1.0, l, u, du, work[W_X, i, 0], work[W_DU, i, 0]
        )
        work[W_DU, i, 0] = du
    if n > 1:
        _right_at(0, _right_factors(0, n, end_weight), work, 0, inv2l, ei)
    for i in range(1, n - 2):
        _right_at(i, (1.0, 1.0, 1.0), work, 0, inv2l, ei)
    if n > 2:
        _right_at(n - 2, _right_factors(n - 2, n, end_weight), work, 0, inv2l, ei)
    _last_right(_right_factors(n - 1, n, end_weight), v, work, acc, 0, inv2l, ei)
    _pin_a(work, acc, 0, end_weight)
    _pin_b(v, vd, acc, 0)
    _chord_sums(vd, acc, 0, u, du)


@njit(cache=True, error_model="numpy", inline="always")
def _left_one(i, f, im, ip, v, vd, work, inv2l, l):
    """``_left_local`` at mass i of a block of one, into its rows (the increments of u and
    du/dt into those of X and du/dt, which the sums replace)."""
    z, sl, hu, hdu, el = _left_local(f, v[im, 0], v[i, 0], v[ip, 0], vd[im, 0], vd[i, 0], inv2l, l)
    work[W_Z, i, 0] = z
    work[W_SL, i, 0] = sl
    work[W_X, i, 0] = hu
    work[W_DU, i, 0] = hdu
    work[W_EL, i, 0] = el


@njit(cache=True, error_model="numpy", inline="always")
def _right_at(i, f, work, c, inv2l, ei):
    """``_right_station`` at mass i < n - 1 of case c, from its rows and the next mass's,
    into its rows."""
    work[W_NU, i, c], work[W_MU, i, c], work[W_G, i, c] = _right_station(
        f, work[W_Z, i, c], work[W_Z, i + 1, c], work[W_SL, i, c], work[W_SL, i + 1, c],
        inv2l, ei,
    )  # fmt: skip


@njit(cache=True, error_model="numpy", inline="always")
def _last_right(f, v, work, acc, c, inv2l, ei):
    """``_right_station`` at the last mass of case c, its segment ending at the pin B."""
    n = v.shape[0]
    work[W_NU, n - 1, c], work[W_MU, n - 1, c], work[W_G, n - 1, c] = _right_station(
        f, work[W_Z, n - 1, c], 0.0, work[W_SL, n - 1, c], _last_slope(v, acc, c), inv2l, ei
    )


# error_model="numpy": a float division raises nothing (an impossible state gives inf or
# nan, which the integrators report as NONFINITE), so that the loops over the cases
# vectorise; numba's default checks every divisor for zero, a branch that keeps them scalar.
@njit(cache=True, error_model="numpy", _nrt=False)
def response(linkage, rigid_tables, table_of_case, row, v, vd, p, vdd, work, acc, forces):
    """Accelerations d2v/dt2 of the foreshortening model, and its joint forces, for a block.

    The moment balance as a chain from A: with S_i, A_i the transverse and axial
    resultants on the part left of a cut just after mass i (S_0 = F23_y, A_0 = F23_x;
    S_i = S_{i-1} + D_yi, A_i = A_{i-1} + D_xi), M_{i+1} - M_i = S_i (X_{i+1} - X_i) -
    A_i (v_{i+1} - v_i) for i = 0..n, M_0 = M_{n+1} = 0, M_i = EI (K v)_i known from the
    state. Marching from A, each mass's d2v/dt2 follows from a scalar equation (it enters
    D_yi directly and D_xi through d2u_i/dt2), with every quantity carried as affine in
    the two unknown scalars A_0 and d2delta/dt2; the slider's balance and the definition
    of d2delta/dt2 then give them (a 2x2 solve per case). Exact: no lagging, no iteration
    (``docs/model.md``, "Solving for the accelerations in O(n)").

    Parameters
    ----------
    linkage : int
        ``SLIDER_CRANK``, or ``FOUR_BAR`` (its rigid rocker in the slider's place): the
        loop that the chord closes (``_chord_terms``, ``four_bar.chord_terms``).
    rigid_tables : ndarray, shape (tables, rows, N_RIGID)
        Tables of ``coupler.rigid_terms``, or of ``four_bar.elastic_rigid_table`` [scaled
        units, see there].
    table_of_case : ndarray of int64, shape (B,)
        The table of each case.
    row : int
        The row of the tables at the crank angle of this evaluation.
    v, vd : ndarray, shape (n, B)
        Deflections from the chord [m] and their rates [m/s], cases innermost.
    p : ndarray, shape (B, N_CONSTANTS)
        Constants of each case (``flexmech.core.layout``).
    vdd : ndarray, shape (n, B)
        Output: the accelerations d2v_i/dt2 [m/s^2].
    work : ndarray, shape (>= N_WORK, n, B)
        Scratch per station (rows ``W_*``); row 1 holds z = T v [1] afterwards, read by
        ``coupler.bending_moments``.
    acc : ndarray, shape (>= N_ACC, B)
        Scratch per case (rows ``R_*``); the 1/(2l) row ``A_INV2L`` [1/m] is read
        afterwards by ``coupler.bending_moments``.
    forces : ndarray, shape (B, 4)
        Output: the joint forces on the coupler in the chord frame [N], x along A->B:
        F23_x, F23_y (by the crank at A), F43_x, F43_y (by the slider or rocker at B).

    Notes
    -----
    The accelerations are undamped, as ``coupler_response``'s: ``eom.evaluate`` subtracts
    Rayleigh damping after (``coupler.rayleigh_damping``).
    With v = dv/dt = 0 every number is the thesis kernel's (a zero may differ in sign).
    The march carries rounding from A to B with a gain per mass of 1 + O(s_{i-1} s_i):
    on beam-like states it stays at rounding (1e-15 of the scale with slopes up to 0.5),
    and only a deflection that zigzags with slopes of +-0.5 from mass to mass (1 mm of
    white noise at n = 40) reaches 1e-11.
    """
    if v.shape[1] == 1:
        _response(linkage, rigid_tables, table_of_case, row, v, vd, p, vdd, work, acc, forces, 1)
    else:
        _response(
            linkage, rigid_tables, table_of_case, row, v, vd, p, vdd, work, acc, forces, v.shape[1]
        )


# Inlined: ``response`` calls it twice, once with a constant block width of one, so that a
# single case's loops over the cases fold away (as ``rk4``'s ``_march``).
@njit(cache=True, error_model="numpy", inline="always")
def _response(linkage, rigid_tables, table_of_case, row, v, vd, p, vdd, work, acc, forces, B):
    """The body of ``response`` for a block of B cases (B = v.shape[1])."""
    n = v.shape[0]
    # The march's state, and pass 1's running sums before it.
    state = acc[R_STATE : R_STATE + 12]
    pass1(v, vd, p, work, acc, state, B)
    if linkage == FOUR_BAR:
        _four_bar_chord_terms(rigid_tables, table_of_case, row, p, acc, B)
    else:
        _chord_terms(rigid_tables, table_of_case, row, p, acc, B)

    # Pass 2, the march from A. It is sequential in the masses, so the cases are the inner
    # loop (it vectorises over the block; a case at a time, its chain of dependent steps
    # made the kernel 2.7 times slower in blocks of 64). Per mass, with
    # P = d2u_{i-1} + h ds^2 - s d2v_{i-1} (the part of d2u_i/dt2 known before d2v_i),
    # A' = A_{i-1} + Q_i + m P (Q_i = -m a_xi without d2u_i) and R_i = a_yi - d2v_i:
    #   S_i = DM_i/DX_i + nu_i A_i,  A_i = A' + m s d2v_i,  S_i = S_{i-1} - m (R_i + d2v_i)
    # give d2v_i = g_i ((S_{i-1} - DM_i/DX_i - nu_i A') / m - R_i), g_i = 1/(1 + nu_i s).
    # Three lanes: the value (A_0 = d2delta = 0), and the responses to a unit A_0 and to a
    # unit d2delta/dt2 (which enters through alpha3 = alpha3(0) + kappa d2delta).
    # The march's state and two of its three outputs in rows of the scratch, so that the
    # kernel allocates nothing and runs without reference counts (``eom``, "Reference
    # counts").
    lanes = work[W_LANES : W_LANES + 2]
    march(v, vd, p, work, acc, state, vdd, lanes, B)
    for c in range(B):
        A, S = state[L_A, c], state[L_S, c]
        A_a, S_a = state[L_A + 4, c], state[L_S + 4, c]
        A_d, S_d = state[L_A + 8, c], state[L_S + 8, c]
        # The two end conditions: the slider, F43_x cos theta3 - F43_y sin theta3 = F43_X
        # with (F43_x, F43_y) = -(A_n, S_n); and d2delta/dt2 = d2u/dt2 at B
        # (``end_ddelta``).
        tan3 = acc[R_TAN, c]
        a11 = A_a - tan3 * S_a
        a12 = (A_d - tan3 * S_d) + acc[R_KF, c]
        b1 = -((A - tan3 * S) + acc[R_FSEC, c])
        d0, a21, d_d = end_ddelta(state, acc, c)
        a22 = d_d - 1.0
        b2 = -d0
        # 1/det: at rest det = -1, so that A_0 keeps the thesis kernel's bits.
        inv_det = 1.0 / (a11 * a22 - a12 * a21)
        acc[R_MARCH, c] = (b1 * a22 - a12 * b2) * inv_det
        acc[R_MARCH + 1, c] = (a11 * b2 - a21 * b1) * inv_det
    # Joint forces: F23 = (A_0, S_0), F43_y = -S_n, F43_x from the slider's balance; in a
    # loop of its own, as the strided stores to ``forces`` keep a loop scalar.
    for c in range(B):
        A0 = acc[R_MARCH, c]
        ddelta = acc[R_MARCH + 1, c]
        F43y = -((state[L_S, c] + state[L_S + 4, c] * A0) + state[L_S + 8, c] * ddelta)
        forces[c, 0] = A0
        forces[c, 1] = acc[R_MU0, c] + acc[R_NU0, c] * A0
        forces[c, 2] = (acc[R_FSEC, c] + acc[R_KF, c] * ddelta) + F43y * acc[R_TAN, c]
        forces[c, 3] = F43y
    # d2v/dt2: the three lanes combined (the value lane is in vdd already).
    for i in range(n):
        for c in range(B):
            a = vdd[i, c] + lanes[0, i, c] * acc[R_MARCH, c]
            vdd[i, c] = a + lanes[1, i, c] * acc[R_MARCH + 1, c]
