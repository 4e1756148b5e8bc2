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

The model constants travel as one float64 array ``p`` (see ``model_constants``).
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

# Layout of the constants array p.
P_L2, P_L3, P_OMEGA2, P_M, P_M4, P_EI, P_L = range(7)
N_CONSTANTS = 7


def model_constants(mech: Mechanism) -> np.ndarray:
    """The float64 array of constants the kernels read (layout: the P_* indices)."""
    n = mech.n_masses
    return np.array(
        [mech.L2, mech.L3, mech.omega2, mech.M3 / n, mech.M4, mech.EI, mech.L3 / (2 * n)],
        dtype=np.float64,
    )


def stations(n: int, L3: float) -> np.ndarray:
    """x_i = (2i - 1) l, i = 1..n, l = L3/(2n) (2.66, 2.67) [m]."""
    return (2.0 * np.arange(1, n + 1) - 1.0) * (L3 / (2.0 * n))


@njit(cache=True)
def apply_T(src, i, dst, j, l):
    """dst[j] = T src[i] for 2-D arrays of rows of length n (rows, not views: at small n
    a view costs more than the arithmetic). T = G^-1 is the tridiagonal stiffness of
    linear elements on the stations: spacing l from the pin A to x_1, 2l between masses,
    l from x_n to the pin B.
    """
    n = src.shape[1]
    if n == 1:
        dst[j, 0] = 2.0 * src[i, 0] / l
        return
    inv2l = 0.5 / l
    dst[j, 0] = 3.0 * inv2l * src[i, 0] - inv2l * src[i, 1]
    for k in range(1, n - 1):
        dst[j, k] = inv2l * (2.0 * src[i, k] - src[i, k - 1] - src[i, k + 1])
    dst[j, n - 1] = 3.0 * inv2l * src[i, n - 1] - inv2l * src[i, n - 2]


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
#: Rows of scratch that ``coupler_response`` needs.
N_WORK = 5


@njit(cache=True)
def rigid_terms(theta2, p):
    """The crank-angle dependent terms of the equation of motion, at theta2 [rad].

    Returns (aA_x, aA_y, omega3^2, alpha3, omega3, F43_X sec theta3, tan theta3): the
    crank-pin acceleration in the coupler frame (first terms of 2.69, 2.70), the coupler's
    rates (2.19, 2.25), and the slider force F43_X = -M4 dds4 (2.77 corrected) already
    divided by cos theta3 as it enters 2.75. They depend on theta2 alone, so a fixed-step
    integrator may tabulate them over one revolution.
    """
    L2 = p[P_L2]
    L3 = p[P_L3]
    om2 = p[P_OMEGA2]
    th3, om3, al3 = coupler_angle(theta2, L2 / L3, om2)
    c2 = math.cos(theta2)
    s2 = math.sin(theta2)
    c3 = math.cos(th3)
    s3 = math.sin(th3)
    w22 = om2 * om2
    w33 = om3 * om3
    aAx = -L2 * w22 * (c2 * c3 + s2 * s3)
    aAy = L2 * w22 * (c2 * s3 - s2 * c3)
    FX = p[P_M4] * (L2 * w22 * c2 + L3 * w33 * c3 + L3 * al3 * s3)
    return aAx, aAy, w33, al3, om3, FX / c3, s3 / c3


@njit(cache=True)
def rigid_table(theta0, dtheta, p, table):
    """table[k] = rigid_terms(theta0 + k dtheta) for every row k."""
    for k in range(table.shape[0]):
        terms = rigid_terms(theta0 + k * dtheta, p)
        for c in range(N_RIGID):
            table[k, c] = terms[c]


@njit(cache=True)
def coupler_dynamics(theta2, v, vd, p, nonlinear, vdd, work):
    """``coupler_response`` at crank angle theta2 [rad]."""
    table = np.empty((1, N_RIGID))
    rigid_table(theta2, 0.0, p, table)
    return coupler_response(table, 0, v, vd, p, nonlinear, vdd, work)


@njit(cache=True)
def coupler_response(table, row, v, vd, p, nonlinear, vdd, work):
    """Accelerations ddv_i of the lumped coupler, and the joint forces.

    Inputs: ``table[row]`` = rigid_terms(theta2, p) (a row of ``rigid_table``), v, vd
    [m, m/s] (length n), constants p, ``nonlinear`` (False: linearised). Writes ddv into
    ``vdd`` [m/s^2]; ``work`` is scratch of shape (N_WORK, n). Returns the joint forces on the
    coupler in its own frame (F23_x, F23_y, F43_x, F43_y) [N]: F23 by the crank at A,
    F43 by the slider at B (x along A->B).
    """
    n = v.shape[0]
    L3 = p[P_L3]
    m = p[P_M]
    EI = p[P_EI]
    l = p[P_L]
    aAx = table[row, 0]
    aAy = table[row, 1]
    w33 = table[row, 2]
    al3 = table[row, 3]
    om3 = table[row, 4]
    FXsec = table[row, 5]
    tan3 = table[row, 6]
    cc = tan3 / L3

    # Scratch rows of work (indexed in place: views would cost more than the arithmetic
    # at small n): 0 D_x, 1 z = T v, 2 r, 3 T r, 4 a copy of v.

    # Axial D'Alembert forces D_xj = -m a_xj (2.69, 2.71). Where they multiply v (in P
    # and N) the linearised model keeps only their rigid part.
    Dx_sum = 0.0
    Dx_v_sum = 0.0
    P = 0.0
    for j in range(n):
        xj = (2.0 * j + 1.0) * l
        rigid = -m * (aAx - w33 * xj)
        elastic = m * (al3 * v[j] + 2.0 * om3 * vd[j])
        Dx_sum += rigid + elastic
        work[0, j] = rigid + elastic if nonlinear else rigid
        Dx_v_sum += work[0, j]
        P += v[j] * work[0, j]
        work[4, j] = v[j]

    # N_i: the axial terms of the moment (2.78 with 2.73-2.76 substituted; the corrected
    # 2.79): v_i FX sec + sum_{j<=i} v_j Dx_j - (x_i/L3) P + v_i sum_{j>i} Dx_j + c v_i P.
    apply_T(work, 4, work, 1, l)
    prefix_vD = 0.0
    prefix_D = 0.0
    P_over_L3 = P / L3
    for i in range(n):
        xi = (2.0 * i + 1.0) * l
        prefix_vD += v[i] * work[0, i]
        prefix_D += work[0, i]
        Ni = v[i] * FXsec + prefix_vD - xi * P_over_L3 + v[i] * (Dx_v_sum - prefix_D)
        if nonlinear:
            Ni += cc * v[i] * P
        # r = EI K v - N, with K = -W^-1 T (2.82, 2.83).
        work[2, i] = -EI * work[1, i] / station_weight(i, n, l) - Ni
    apply_T(work, 2, work, 3, l)

    if nonlinear:
        # Sherman-Morrison on m (G + c v x^T) w = r, with x^T T = (L3/l) e_n^T.
        k = cc * L3 / l
        gain = k * work[2, n - 1] / (1.0 + k * v[n - 1])
        inv_m = 1.0 / m
        for i in range(n):
            work[3, i] = (work[3, i] - gain * work[1, i]) * inv_m
    else:
        S0 = 0.0
        for j in range(n):
            xj = (2.0 * j + 1.0) * l
            S0 += xj * (aAy + al3 * xj)
        for i in range(n):
            work[3, i] = work[3, i] / m - cc * work[1, i] * S0

    sum_w = 0.0
    sum_xw = 0.0
    for i in range(n):
        xi = (2.0 * i + 1.0) * l
        wi = work[3, i]
        vdd[i] = wi - (aAy + al3 * xi - w33 * v[i])
        sum_w += wi
        sum_xw += xi * wi

    # Joint forces, with D_yj = -m w_j: 2.73, 2.74, 2.75 (corrected), 2.76.
    F43y = (m * sum_xw + P) / L3
    F23y = -F43y + m * sum_w
    F43x = FXsec + F43y * tan3
    F23x = -F43x - Dx_sum
    return F23x, F23y, F43x, F43y


@njit(cache=True)
def bending_moments(V, k, p, out):
    """out[k] = M_i = EI (d2v/dx2)_i of the deflections V[k], difference operator 2.82 [N m]."""
    n = V.shape[1]
    l = p[P_L]
    apply_T(V, k, out, k, l)
    for i in range(n):
        out[k, i] = -p[P_EI] * out[k, i] / station_weight(i, n, l)


@njit(cache=True)
def response_histories(theta, V, VD, p, nonlinear, forces, moments):
    """Joint forces (k, 4) [N] and bending moments (k, n) [N m] along a stored history."""
    n = V.shape[1]
    vdd = np.empty(n)
    work = np.empty((N_WORK, n))
    for k in range(theta.shape[0]):
        f = coupler_dynamics(theta[k], V[k], VD[k], p, nonlinear, vdd, work)
        for c in range(4):
            forces[k, c] = f[c]
        bending_moments(V, k, p, moments)


def stiffness_operator(n: int, l: float) -> np.ndarray:
    """Dense T W^-1 T [1/m^3]: at rest, m ddv = -EI (T W^-1 T) v (symmetric, positive)."""
    T = np.empty((n, n))
    for k in range(n):
        apply_T(np.eye(n), k, T, k, l)  # row k of T (T is symmetric)
    W = np.array([station_weight(i, n, l) for i in range(n)])
    return T @ (T / W[:, None])
