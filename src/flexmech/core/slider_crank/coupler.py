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

from ..beam import apply_T, finish_link, summarise_link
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
N_RIGID = 7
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
    (aA_x, aA_y, omega3^2, alpha3, omega3, F43_X sec theta3, tan theta3), i.e. the
    crank-pin acceleration in the coupler frame (first terms of 2.69, 2.70), the coupler's
    rates (2.19, 2.25), and the slider force F43_X = -M4 dds4 (2.77 corrected) divided by
    cos theta3 as it enters 2.75. A case scales them by L3 omega2^2, omega2^2, omega2^2,
    omega2, M4 L3 omega2^2 and 1 (``case_rigid``). They depend on theta2 alone, so a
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
    return aAx, aAy, w33, al3, om3, FX / c3, s3 / c3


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


@njit(cache=True)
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


# Inlined: called as a function, once a right-hand side, it cost the thesis model 14 % of
# an RK4 step at n = 9 (make bench, 2126 against 1866 ns).
@njit(cache=True, inline="always")
def rayleigh_damping(vd, p, work, acc, vdd):
    """Subtract Rayleigh damping from the accelerations of a block: ddv -= (alpha + beta S) dv.

    In the accelerations' own coordinates, where the coupler at rest reads
    ddv + S v = ..., S = (EI/m) T W^-1 T, so that mode k has the damping ratio
    alpha/(2 omega_k) + beta omega_k/2 (``docs/model.md``, section 7). Applied in O(n)
    with two passes of T; nothing is done when no case of the block is damped. Shared by
    every model of the coupler (``coupler_response``, ``foreshortening``): the damping
    is a transverse force on each mass that the balances see only through D_y + (force)
    = -m w, so it comes after the undamped solve and leaves the joint forces alone.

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
    end_weight = 2.0 if n == 1 else 4.0 / 3.0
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


@njit(cache=True)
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
        read afterwards by ``bending_moments``.
    acc : ndarray, shape (N_ACC, B)
        Scratch per case (rows 0-6 the scaled ``rigid_terms`` of ``case_rigid``, sums,
        and 1/(2l) [1/m], 1/m [1/kg], 1/L3 [1/m] in the rows ``A_INV2L``, ``A_INV_M``,
        ``A_INV_L3``); the 1/(2l) row is read afterwards by ``bending_moments``.
    forces : ndarray, shape (B, 4)
        Output: the joint forces on the coupler in its own frame [N], x along A->B:
        F23_x, F23_y (by the crank at A), F43_x, F43_y (by the slider at B).

    Notes
    -----
    Rayleigh damping (``P_ALPHA``, ``P_BETA`` of ``p``) is applied to ``vdd`` when any
    case of the block has it; the joint forces are those of the undamped accelerations w.
    """
    case_rigid(rigid_tables, table_of_case, row, p, acc)
    coupler_solve(v, vd, p, nonlinear, vdd, work, acc, forces)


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
    """
    n = v.shape[0]
    B = v.shape[1]
    for c in range(B):
        for k in range(7, 15):
            acc[k, c] = 0.0
        acc[A_INV2L, c] = 0.5 / p[c, P_L]
        acc[A_INV_M, c] = 1.0 / p[c, P_M]
        acc[A_INV_L3, c] = 1.0 / p[c, P_L3]
    # acc rows: 0 aA_x, 1 aA_y, 2 omega3^2, 3 alpha3, 4 omega3, 5 F43_X sec, 6 tan theta3,
    # 7 sum D_x, 8 sum of the D_x that multiply v, 9 P = sum v D_x, 10, 11 prefix sums,
    # 12 Sherman-Morrison gain or S0, 13 sum w, 14 sum x w.

    # Axial D'Alembert forces D_xj = -m a_xj (2.69, 2.71). Where they multiply v (in P
    # and N) the linearised model keeps only their rigid part.
    for j in range(n):
        for c in range(B):
            m = p[c, P_M]
            xj = (2.0 * j + 1.0) * p[c, P_L]
            rigid = -m * (acc[0, c] - acc[2, c] * xj)
            elastic = m * (acc[3, c] * v[j, c] + 2.0 * acc[4, c] * vd[j, c])
            acc[7, c] += rigid + elastic
            work[0, j, c] = rigid + elastic if nonlinear else rigid
            acc[8, c] += work[0, j, c]
            acc[9, c] += v[j, c] * work[0, j, c]
            work[4, j, c] = v[j, c]

    # N_i: the axial terms of the moment (2.78 with 2.73-2.76 substituted; the corrected
    # 2.79): v_i FX sec + sum_{j<=i} v_j Dx_j - (x_i/L3) P + v_i sum_{j>i} Dx_j + c v_i P,
    # c = tan theta3 / L3; then r = EI K v - N with K = -W^-1 T (2.82, 2.83).
    apply_T(work, 4, 1, acc, A_INV2L, n)
    # 1/W_i: 1/(2l) inside, 1/(1.5 l) at the end masses, 1/l for a single mass.
    end_weight = 2.0 if n == 1 else 4.0 / 3.0
    for i in range(n):
        w_factor = end_weight if (i == 0 or i == n - 1) else 1.0
        for c in range(B):
            xi = (2.0 * i + 1.0) * p[c, P_L]
            acc[10, c] += v[i, c] * work[0, i, c]
            acc[11, c] += work[0, i, c]
            Ni = (
                v[i, c] * acc[5, c]
                + acc[10, c]
                - xi * acc[9, c] * acc[A_INV_L3, c]
                + v[i, c] * (acc[8, c] - acc[11, c])
            )
            if nonlinear:
                Ni += acc[6, c] * acc[A_INV_L3, c] * v[i, c] * acc[9, c]
            inv_w = w_factor * acc[A_INV2L, c]
            work[2, i, c] = -p[c, P_EI] * work[1, i, c] * inv_w - Ni
    apply_T(work, 2, 3, acc, A_INV2L, n)

    if nonlinear:
        # Sherman-Morrison on m (G + c v x^T) w = r, with x^T T = (L3/l) e_n^T.
        for c in range(B):
            k = acc[6, c] / p[c, P_L]
            acc[12, c] = k * work[2, n - 1, c] / (1.0 + k * v[n - 1, c])
        for i in range(n):
            for c in range(B):
                work[3, i, c] = (work[3, i, c] - acc[12, c] * work[1, i, c]) * acc[A_INV_M, c]
    else:
        # The rank-one term at its rigid value: c v x^T (aA_y + alpha3 x), S0 = x^T (...).
        for j in range(n):
            for c in range(B):
                xj = (2.0 * j + 1.0) * p[c, P_L]
                acc[12, c] += xj * (acc[1, c] + acc[3, c] * xj)
        for i in range(n):
            for c in range(B):
                cc = acc[6, c] * acc[A_INV_L3, c]
                work[3, i, c] = work[3, i, c] * acc[A_INV_M, c] - cc * work[1, i, c] * acc[12, c]

    for i in range(n):
        for c in range(B):
            xi = (2.0 * i + 1.0) * p[c, P_L]
            wi = work[3, i, c]
            vdd[i, c] = wi - (acc[1, c] + acc[3, c] * xi - acc[2, c] * v[i, c])
            acc[13, c] += wi
            acc[14, c] += xi * wi

    # Rows 0, 2, 4 of work are free now.
    rayleigh_damping(vd, p, work, acc, vdd)

    # Joint forces, with D_yj = -m w_j: 2.73, 2.74, 2.75 (corrected), 2.76.
    for c in range(B):
        m = p[c, P_M]
        F43y = (m * acc[14, c] + acc[9, c]) * acc[A_INV_L3, c]
        F43x = acc[5, c] + F43y * acc[6, c]
        forces[c, 0] = -F43x - acc[7, c]
        forces[c, 1] = -F43y + m * acc[13, c]
        forces[c, 2] = F43x
        forces[c, 3] = F43y


@njit(cache=True)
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
    end_weight = 2.0 if n == 1 else 4.0 / 3.0
    for i in range(n):
        w_factor = end_weight if (i == 0 or i == n - 1) else 1.0
        for c in range(work.shape[2]):
            out[i, c] = -p[c, P_EI] * work[1, i, c] * w_factor * acc[A_INV2L, c]


@njit(cache=True)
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
    summarise_link(v, p[c, P_SIGMA], c, last, summary, moments, S_PEAK_MID)
    summarise_forces(forces, c, summary)


@njit(cache=True)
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


@njit(cache=True)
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
