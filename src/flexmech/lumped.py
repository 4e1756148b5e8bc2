"""The lumped-mass model of the elastic coupler: its equation of motion, in one place.

Çömen (2011), Sections 2.2-2.4, eqs. 2.65-2.85, with the corrections of
``shared/CONVENTIONS.md``; the derivation is in ``docs/model.md``.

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
G^-1 = T is tridiagonal (the linear-element stiffness matrix on the stations 0, x_1 ..
x_n, L3, for which K = -W^-1 T with W_i the half-sum of the two adjacent spacings), and
x^T T = (L3/l) e_n^T, so the Sherman-Morrison formula gives w in O(n) without any
linear solve. The linearised variant drops every product of v with v, dv or ddv.

Every kernel works on a block of B cases in lockstep: deflections are arrays (n, B),
cases innermost, so that the same arithmetic for many cases vectorises; a single case
is a block of one. The constants travel as rows of a float64 array ``p`` (B, N_CONSTANTS)
(see ``model_constants``), the crank-angle terms as rows of a table for the block's one
length ratio (see ``rigid_terms``).
Kernels are compiled without fastmath: with it, code compiled in-process and code
loaded from numba's cache round differently (seen: 4e-18 m), and archived datasets
must not depend on which process compiled the kernel.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .kinematics import coupler_angle
from .parameters import Mechanism

# Layout of a row of the constants array p.
P_L2, P_L3, P_OMEGA2, P_M, P_M4, P_EI, P_L, P_SIGMA, P_BOUND, P_ALPHA, P_BETA = range(11)
N_CONSTANTS = 11


def model_constants(mech: Mechanism) -> np.ndarray:
    """One row of kernel constants (layout: the P_* indices); P_SIGMA = (h/2)/I [1/m^3];
    P_BOUND the |v| at which an integrator stops a case as diverged (L3 [m]); P_ALPHA,
    P_BETA the Rayleigh damping coefficients [1/s], [s]."""
    n = mech.n_masses
    return np.array(
        [
            mech.L2, mech.L3, mech.omega2, mech.M3 / n, mech.M4, mech.EI, mech.L3 / (2 * n),
            0.5 * mech.h / mech.I, mech.L3, mech.rayleigh_alpha, mech.rayleigh_beta,
        ],
        dtype=np.float64,
    )


def stations(n: int, L3: float) -> np.ndarray:
    """x_i = (2i - 1) l, i = 1..n, l = L3/(2n) (2.66, 2.67) [m]."""
    return (2.0 * np.arange(1, n + 1) - 1.0) * (L3 / (2.0 * n))


@njit(cache=True)
def apply_T(work, src, dst, acc):
    """work[dst] = T work[src] for every case of the block; work is (rows, n, B).

    T = G^-1 is the tridiagonal stiffness of linear elements on the stations: spacing l
    from the pin A to x_1, 2l between masses, l from x_n to the pin B; acc[A_INV2L] holds
    1/(2l) per case. Rows are indexed in place: at small n a view would cost more than
    the arithmetic.
    """
    n = work.shape[1]
    B = work.shape[2]
    for c in range(B):
        inv2l = acc[A_INV2L, c]
        if n == 1:
            work[dst, 0, c] = 4.0 * inv2l * work[src, 0, c]
            continue
        work[dst, 0, c] = inv2l * (3.0 * work[src, 0, c] - work[src, 1, c])
        work[dst, n - 1, c] = inv2l * (3.0 * work[src, n - 1, c] - work[src, n - 2, c])
    for k in range(1, n - 1):
        for c in range(B):
            work[dst, k, c] = acc[A_INV2L, c] * (2.0 * work[src, k, c] - work[src, k - 1, c] - work[src, k + 1, c])


@njit(cache=True)
def station_weight(i, n, l):
    """W_i = half the sum of the spacings either side of station i (0-based) [m]."""
    if n == 1:
        return l
    if i == 0 or i == n - 1:
        return 1.5 * l
    return 2.0 * l


#: Number of crank-angle dependent terms returned by ``rigid_terms``.
N_RIGID = 7
#: Rows of the per-station scratch ``work`` (N_WORK, n, B) of ``coupler_response``.
N_WORK = 5
#: Rows of the per-case scratch ``acc`` (N_ACC, B) of ``coupler_response``; the last
#: three hold 1/(2l), 1/m and 1/L3 (divisions hoisted out of the loops over stations).
N_ACC = 18
A_INV2L, A_INV_M, A_INV_L3 = 15, 16, 17


@njit(cache=True)
def rigid_terms(theta2, lam):
    """The crank-angle dependent terms of the equation of motion, at theta2 [rad].

    For length ratio lam = L2/L3, in units of omega2 = 1 rad/s, L3 = 1 m, M4 = 1 kg:
    (aA_x, aA_y, omega3^2, alpha3, omega3, F43_X sec theta3, tan theta3), i.e. the
    crank-pin acceleration in the coupler frame (first terms of 2.69, 2.70), the coupler's
    rates (2.19, 2.25), and the slider force F43_X = -M4 dds4 (2.77 corrected) divided by
    cos theta3 as it enters 2.75. A case scales them by L3 omega2^2, omega2^2, omega2^2,
    omega2, M4 L3 omega2^2 and 1 (``case_rigid``). They depend on theta2 alone, so a
    fixed-step integrator tabulates them over one revolution, once for all the cases of
    a block.
    """
    th3, om3, al3 = coupler_angle(theta2, lam, 1.0)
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
def rigid_table(theta0, dtheta, lam, table):
    """table[k] = rigid_terms(theta0 + k dtheta, lam) for every row k."""
    for k in range(table.shape[0]):
        terms = rigid_terms(theta0 + k * dtheta, lam)
        for c in range(N_RIGID):
            table[k, c] = terms[c]


@njit(cache=True)
def case_rigid(bank, tab, row, p, acc):
    """acc[0:7, c] = the terms of bank[tab[c], row] scaled to case c (see ``rigid_terms``)."""
    for c in range(p.shape[0]):
        t = tab[c]
        om = p[c, P_OMEGA2]
        w2 = om * om
        a = p[c, P_L3] * w2
        acc[0, c] = bank[t, row, 0] * a
        acc[1, c] = bank[t, row, 1] * a
        acc[2, c] = bank[t, row, 2] * w2
        acc[3, c] = bank[t, row, 3] * w2
        acc[4, c] = bank[t, row, 4] * om
        acc[5, c] = bank[t, row, 5] * p[c, P_M4] * a
        acc[6, c] = bank[t, row, 6]


@njit(cache=True)
def coupler_response(bank, tab, row, v, vd, p, nonlinear, vdd, work, acc, forces):
    """Accelerations ddv_i of the lumped coupler, and the joint forces, for a block.

    Inputs: ``bank[tab[c], row]`` = rigid_terms(theta2, L2/L3) of case c (a bank of
    tables, one per length ratio and step, shared by the cases that have them), v, vd [m, m/s] of shape (n, B), constants p (B, N_CONSTANTS), ``nonlinear`` (False:
    linearised). Writes ddv (n, B) [m/s^2] into ``vdd`` and the joint forces on the
    coupler in its own frame into ``forces`` (B, 4): F23_x, F23_y (by the crank at A),
    F43_x, F43_y (by the slider at B) [N], x along A->B. Scratch: ``work`` (N_WORK, n, B):
    0 D_x, 1 z = T v, 2 r, 3 T r, 4 a copy of v; ``acc`` (N_ACC, B) per-case sums.
    """
    n = v.shape[0]
    B = v.shape[1]
    case_rigid(bank, tab, row, p, acc)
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
    apply_T(work, 4, 1, acc)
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
    apply_T(work, 2, 3, acc)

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

    # Rayleigh damping, in the accelerations' own coordinates where the system at rest
    # reads ddv + S v = ..., S = (EI/m) T W^-1 T: ddv -= (alpha + beta S) dv, so mode k
    # has damping ratio alpha/(2 omega_k) + beta omega_k/2. Rows 0, 2, 4 are free now.
    damped = False
    for c in range(B):
        if p[c, P_ALPHA] != 0.0 or p[c, P_BETA] != 0.0:
            damped = True
    if damped:
        for i in range(n):
            for c in range(B):
                work[4, i, c] = vd[i, c]
        apply_T(work, 4, 0, acc)
        for i in range(n):
            w_factor = end_weight if (i == 0 or i == n - 1) else 1.0
            for c in range(B):
                work[0, i, c] *= w_factor * acc[A_INV2L, c]
        apply_T(work, 0, 2, acc)
        for i in range(n):
            for c in range(B):
                s_dv = p[c, P_EI] * acc[A_INV_M, c] * work[2, i, c]
                vdd[i, c] -= p[c, P_ALPHA] * vd[i, c] + p[c, P_BETA] * s_dv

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
    """out[i, c] = M_i = EI (d2v/dx2)_i [N m] from z = T v in work[1] (2.82, sagging positive).

    ``acc`` is that of the ``coupler_response`` call that filled work[1] (for 1/(2l)).
    """
    n = work.shape[1]
    end_weight = 2.0 if n == 1 else 4.0 / 3.0
    for i in range(n):
        w_factor = end_weight if (i == 0 or i == n - 1) else 1.0
        for c in range(work.shape[2]):
            out[i, c] = -p[c, P_EI] * work[1, i, c] * w_factor * acc[A_INV2L, c]


#: Table index of a single case: its own table, number 0.
ONE = np.zeros(1, dtype=np.int64)


class Block:
    """Scratch and outputs of ``coupler_response`` for B cases of n masses."""

    def __init__(self, n: int, B: int = 1):
        self.vdd = np.zeros((n, B))
        self.work = np.zeros((N_WORK, n, B))
        self.acc = np.zeros((N_ACC, B))
        self.forces = np.zeros((B, 4))


def coupler_dynamics(theta2: float, v, vd, mech: Mechanism, nonlinear: bool = True):
    """ddv (n,) and joint forces (4,) of one case at crank angle theta2 [rad] (from Python)."""
    p = model_constants(mech)[None, :]
    table = np.empty((1, 1, N_RIGID))
    rigid_table(theta2, 0.0, mech.length_ratio, table[0])
    v2 = np.ascontiguousarray(np.asarray(v, float)[:, None])
    vd2 = np.ascontiguousarray(np.asarray(vd, float)[:, None])
    b = Block(mech.n_masses)
    coupler_response(table, ONE, 0, v2, vd2, p, nonlinear, b.vdd, b.work, b.acc, b.forces)
    return b.vdd[:, 0].copy(), b.forces[0].copy()


@njit(cache=True)
def response_histories(theta, lam, V, VD, p, nonlinear, forces, moments):
    """Joint forces (k, 4, B) [N] and bending moments (k, n, B) [N m] along stored histories.

    theta (k,) crank angles [rad]; V, VD (k, n, B) the states of a block of one length ratio.
    """
    n = V.shape[1]
    B = V.shape[2]
    table = np.empty((1, 1, N_RIGID))
    tab = np.zeros(B, dtype=np.int64)
    vdd = np.empty((n, B))
    work = np.empty((N_WORK, n, B))
    acc = np.empty((N_ACC, B))
    f = np.empty((B, 4))
    for k in range(theta.shape[0]):
        rigid_table(theta[k], 0.0, lam, table[0])
        coupler_response(table, tab, 0, V[k], VD[k], p, nonlinear, vdd, work, acc, f)
        forces[k] = f.T
        bending_moments(work, p, acc, moments[k])


def stiffness_operator(n: int, l: float) -> np.ndarray:
    """Dense T W^-1 T [1/m^3]: at rest, m ddv = -EI (T W^-1 T) v (symmetric, positive)."""
    work = np.zeros((2, n, n))
    work[0] = np.eye(n)
    acc = np.zeros((N_ACC, n))
    acc[A_INV2L] = 0.5 / l
    apply_T(work, 0, 1, acc)  # column c of T is T e_c
    T = work[1]
    W = np.array([station_weight(i, n, l) for i in range(n)])
    return T @ (T / W[:, None])
