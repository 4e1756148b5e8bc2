"""A second, independent implementation of the lumped model in plain dense numpy.

It follows the thesis's own route literally and shares no code with ``lumped``: the
acceleration of each mass from the vector formula 2.41 projected on the coupler frame,
the D'Alembert forces 2.71/2.72, the joint forces 2.73-2.77 (as corrected in
``docs/conventions.md``), the bending moment 2.78 as explicit sums, and the difference matrix 2.82
built from the node spacings. The moment is affine in the unknown accelerations, so its
matrix is assembled column by column and solved densely (O(n^3)). The linearised model
replaces, wherever a force multiplies a deflection, that force by its rigid-body value
(v, dv, ddv = 0): exactly "products of v with v, dv, ddv dropped".

Rayleigh damping (``docs/model.md``, section 7) enters as what it is, a transverse force
-m (alpha dv + beta S dv) on each mass, added to its D'Alembert force D_y in every
balance (2.73-2.78). S, the stiffness per mass at rest, is built densely from this
module's own matrices: at rest the moment is m G ddv with G the Green's matrix that
2.73-2.78 assemble, and EI K v = M gives ddv = -S v with S = -EI (m G)^-1 K.

Slow by design: it checks the fast kernel and is the baseline of the benchmarks.
"""

from __future__ import annotations

import numpy as np

from ..model.four_bar import BRANCHES, FourBar
from ..model.mechanism import Mechanism


def difference_matrix(n: int, L3: float) -> np.ndarray:
    """(d2v/dx2)_i on the nodes 0, x_1..x_n, L3 (2.82) with v = 0 at both pins [1/m^2].

    Built from the node spacings by the three-point formula of unequal spacing, not from
    the closed form 2.83, so that it checks the corrected 2.83 independently.

    Parameters
    ----------
    n : int
        Number of masses.
    L3 : float
        Coupler length [m].

    Returns
    -------
    ndarray, shape (n, n)
        K with (K v)_i the second difference at station i [1/m^2].
    """
    nodes = np.concatenate([[0.0], (2.0 * np.arange(1, n + 1) - 1.0) * L3 / (2 * n), [L3]])
    K = np.zeros((n, n))
    for i in range(1, n + 1):
        dl = nodes[i] - nodes[i - 1]
        dr = nodes[i + 1] - nodes[i]
        den = dl * dr * (dl + dr)
        if i - 1 >= 1:
            K[i - 1, i - 2] = 2.0 * dr / den
        K[i - 1, i - 1] = -2.0 * (dl + dr) / den
        if i + 1 <= n:
            K[i - 1, i] = 2.0 * dl / den
    return K


def four_bar_state(mech: FourBar, theta2: float) -> tuple[float, float, float, float]:
    """theta3, omega3, theta4, omega4 of the rigid four-bar at theta2, solved as in
    ``_four_bar_state`` (the FE model's start, ``flexmech.verification.fe``).

    Parameters
    ----------
    mech : FourBar
        The case.
    theta2 : float
        Crank angle [rad].

    Returns
    -------
    tuple of float
        theta3 [rad], omega3 [rad/s], theta4 [rad], omega4 [rad/s].
    """
    th3, om3, th4, om4 = _four_bar_solution(mech, theta2)[:4]
    return th3, om3, th4, om4


def _four_bar_solution(mech: FourBar, theta2: float):
    """(theta3, omega3, theta4, omega4, alpha3, alpha4) by the steps of ``_four_bar_state``."""
    L1, L2, L3, L4 = mech.lengths
    w = mech.omega2
    e2 = np.array([np.cos(theta2), np.sin(theta2)])
    A = L2 * e2
    D = np.array([L1, 0.0]) - A
    d = np.hypot(*D)
    a = (L3**2 - L4**2 + d**2) / (2 * d)
    h = np.sqrt(L3**2 - a**2)
    B = A + a * D / d + BRANCHES[mech.branch] * h * np.array([-D[1], D[0]]) / d
    th3 = np.arctan2(*(B - A)[::-1])
    th4 = np.arctan2(*(B - np.array([L1, 0.0]))[::-1])
    e3 = np.array([np.cos(th3), np.sin(th3)])
    e4 = np.array([np.cos(th4), np.sin(th4)])
    # d/dt of L2 e2 + L3 e3 = L1 + L4 e4: L3 om3 (perp e3) - L4 om4 (perp e4) = -L2 w perp e2.
    J = np.column_stack([L3 * _PERP @ e3, -L4 * _PERP @ e4])
    om3, om4 = np.linalg.solve(J, -L2 * w * _PERP @ e2)
    # d2/dt2: the same matrix on (al3, al4), the centripetal terms on the right.
    al3, al4 = np.linalg.solve(J, L2 * w**2 * e2 + L3 * om3**2 * e3 - L4 * om4**2 * e4)
    return th3, om3, th4, om4, al3, al4


#: Turns a vector +90 degrees.
_PERP = np.array([[0.0, -1.0], [1.0, 0.0]])


def _four_bar_state(mech: FourBar, theta2: float):
    """The rigid four-bar at theta2, solved here on its own: B where the circles about A
    (radius L3) and O4 (L4) meet, on the branch's side of the line A -> O4; the rates and
    accelerations from the loop's derivatives as 2x2 linear solves; the rocker's moment
    balance about O4, I4 alpha4 = L4 (F34 . n4), as the condition F43 . n4 = -I4 alpha4/L4
    on the force the coupler gets at B (n4 = e^{i theta4} turned +90 degrees)."""
    L2, L4, w = mech.L2, mech.lengths[3], mech.omega2
    th3, om3, th4, om4, al3, al4 = _four_bar_solution(mech, theta2)
    e2 = np.array([np.cos(theta2), np.sin(theta2)])
    e3 = np.array([np.cos(th3), np.sin(th3)])
    e4 = np.array([np.cos(th4), np.sin(th4)])
    perp = _PERP
    aA = -L2 * w**2 * e2
    ex, ey = e3, perp @ e3
    return th3, om3, al3, aA @ ex, aA @ ey, (perp @ e4, -mech.I4 * al4 / L4)


def _rigid_state(mech: Mechanism, theta2: float):
    """(theta3, omega3, alpha3, aA_x, aA_y, (n, F_n)): the rigid linkage at theta2, and
    what the body at B imposes on the force F43 on the coupler there: F43 . n = F_n
    (n a global unit vector; the slider: n = X, F_n = F43_X = -M4 dds4, 2.77)."""
    if isinstance(mech, FourBar):
        return _four_bar_state(mech, theta2)
    L2, L3, w = mech.L2, mech.L3, mech.omega2
    th3 = np.arcsin((mech.e - L2 * np.sin(theta2)) / L3)  # 2.13 with the offset e
    # First and second time derivatives of 2.13, solved for omega3 and alpha3.
    om3 = -L2 * w * np.cos(theta2) / (L3 * np.cos(th3))
    al3 = (L2 * w**2 * np.sin(theta2) + L3 * om3**2 * np.sin(th3)) / (L3 * np.cos(th3))
    aA = -L2 * w**2 * np.array([np.cos(theta2), np.sin(theta2)])
    ex = np.array([np.cos(th3), np.sin(th3)])
    ey = np.array([-np.sin(th3), np.cos(th3)])
    dds4 = (
        -L2 * w**2 * np.cos(theta2) - L3 * al3 * np.sin(th3) - L3 * om3**2 * np.cos(th3)
    )  # d2/dt2 of 2.12
    return th3, om3, al3, aA @ ex, aA @ ey, (np.array([1.0, 0.0]), -mech.M4 * dds4)


def _moment(mech: Mechanism, theta2, v, vd, vdd, linear=False, damping=None):
    """Bending moments M_i (2.78) and joint forces (F23x, F23y, F43x, F43y), local frame.

    ``damping``, if given, is the transverse damping force on each mass [N], added to its
    D'Alembert force D_y (it multiplies no deflection, so the linear variant keeps it).
    """
    n, L3 = mech.n_masses, mech.L3
    m = mech.M3 / n
    x = (2.0 * np.arange(1, n + 1) - 1.0) * L3 / (2 * n)
    th3, om3, al3, aAx, aAy, (normal, F_n) = _rigid_state(mech, theta2)
    ex = np.array([np.cos(th3), np.sin(th3)])
    ey = np.array([-np.sin(th3), np.cos(th3)])

    def dalembert(v, vd, vdd):
        """D'Alembert forces (D_x, D_y) [N] of the masses for the state (v, vd, vdd)."""
        # 2.41 with s = x i, u = v j, k x i = j, k x j = -i, projected on (i, j).
        ax = aAx + al3 * (-v) - om3**2 * x + 2.0 * om3 * (-vd)
        ay = aAy + al3 * x - om3**2 * v + vdd
        return -m * ax, -m * ay  # 2.71, 2.72

    def joint_forces(v, Dx, Dy, Dx_v):
        """(F23x, F23y, F43x, F43y) [N] from the D'Alembert forces (2.73-2.77, corrected)."""
        F43y = -np.sum(x * Dy) / L3 + np.sum(v * Dx_v) / L3  # 2.73
        F23y = -F43y - np.sum(Dy)  # 2.74
        # F43 . n = F_n with F43 = F43x ex + F43y ey (2.75 corrected, for the slider).
        F43x = (F_n - F43y * (ey @ normal)) / (ex @ normal)
        F23x = -F43x - np.sum(Dx)  # 2.76
        return F23x, F23y, F43x, F43y

    Dx, Dy = dalembert(v, vd, vdd)
    if damping is not None:
        Dy = Dy + damping
    zero = 0.0 * v
    # The forces that multiply a deflection: the full ones, or their rigid part.
    Dx_v, Dy_v = dalembert(zero, zero, zero) if linear else (Dx, Dy)
    F23x, F23y, F43x, F43y = joint_forces(v, Dx, Dy, Dx_v)
    F23x_v = joint_forces(zero, Dx_v, Dy_v, Dx_v)[0] if linear else F23x
    M = np.empty(n)
    for i in range(n):
        s = F23y * x[i] - F23x_v * v[i]
        for j in range(i + 1):
            s += (x[i] - x[j]) * Dy[j] - (v[i] - v[j]) * Dx_v[j]  # 2.78
        M[i] = s
    return M, (F23x, F23y, F43x, F43y)


def _acceleration_matrix(mech: Mechanism, theta2: float, v, vd, linear: bool, damping=None):
    """M(ddv) = A ddv + M0: the moment's matrix and offset, column by column.

    M is affine in ddv. Its matrix comes from a central difference with a large step:
    exact for an affine map, and the step makes the rounding of M0 negligible.
    """
    n = mech.n_masses
    zero = np.zeros(n)
    M0, _ = _moment(mech, theta2, v, vd, zero, linear, damping)
    big = 1e10
    A = np.empty((n, n))
    for k in range(n):
        e = zero.copy()
        e[k] = big
        A[:, k] = (
            _moment(mech, theta2, v, vd, e, linear, damping)[0]
            - _moment(mech, theta2, v, vd, -e, linear, damping)[0]
        ) / (2 * big)
    return A, M0


def stiffness_per_mass(mech: Mechanism) -> np.ndarray:
    """S of the coupler at rest, ddv = -S v [1/s^2], from this module's own matrices.

    At rest (v = dv = 0, so no force multiplies a deflection) the moment 2.78 is
    m G ddv, G the Green's matrix of the pinned beam that the balances 2.73-2.78
    assemble; EI K v = m G ddv (2.61, 2.82) gives S = -EI (m G)^-1 K. Its eigenvalues are
    the squared lumped natural frequencies; ``docs/model.md`` writes the same S as
    (EI/m) T W^-1 T.

    Parameters
    ----------
    mech : Mechanism
        The coupler (its length, section, material and ``n_masses``).

    Returns
    -------
    ndarray, shape (n, n)
        S [1/s^2] (symmetric up to rounding).
    """
    n = mech.n_masses
    zero = np.zeros(n)
    # The rest state's moment matrix: m G, whatever the crank angle (its rigid terms are
    # the offset M0, not part of the matrix).
    mG, _ = _acceleration_matrix(mech, 0.0, zero, zero, linear=False)
    return -mech.EI * np.linalg.solve(mG, difference_matrix(n, mech.L3))


def damping_forces(mech: Mechanism, vd) -> np.ndarray:
    """Rayleigh damping force on each mass, -m (alpha dv + beta S dv) [N] (model.md, 7).

    Parameters
    ----------
    mech : Mechanism
        The case: ``rayleigh_alpha`` [1/s], ``rayleigh_beta`` [s].
    vd : array_like, shape (n,)
        Deflection rates [m/s].

    Returns
    -------
    ndarray, shape (n,)
        The transverse force on each mass [N]; mode k of S decays with ratio
        alpha/(2 omega_k) + beta omega_k/2.
    """
    vd = np.asarray(vd, dtype=float)
    m = mech.M3 / mech.n_masses
    f = -m * mech.rayleigh_alpha * vd
    if mech.rayleigh_beta != 0.0:
        f = f - m * mech.rayleigh_beta * (stiffness_per_mass(mech) @ vd)
    return f


def accelerations(mech: Mechanism, theta2: float, v, vd, linear: bool = False):
    """ddv of the lumped model, and the joint forces, from EI K v = M by a dense solve.

    Parameters
    ----------
    mech : Mechanism
        The case; its Rayleigh damping, if any, is a force on each mass
        (``damping_forces``) in every balance.
    theta2 : float
        Crank angle [rad].
    v, vd : array_like, shape (n,)
        Deflections [m] and their rates [m/s].
    linear : bool
        The linearised variant (forces that multiply v at their rigid value) if True.

    Returns
    -------
    vdd : ndarray, shape (n,)
        Accelerations [m/s^2].
    forces : tuple of float
        (F23x, F23y, F43x, F43y) on the coupler in its frame [N]. The damping forces
        are part of the balances, so they are those of the undamped motion's
        D'Alembert forces: D_y + damping = -m (transverse acceleration without damping).
    """
    n = mech.n_masses
    v, vd = np.asarray(v, dtype=float), np.asarray(vd, dtype=float)
    damped = mech.rayleigh_alpha != 0.0 or mech.rayleigh_beta != 0.0
    damping = damping_forces(mech, vd) if damped else None
    A, M0 = _acceleration_matrix(mech, theta2, v, vd, linear, damping)
    vdd = np.linalg.solve(A, mech.EI * (difference_matrix(n, mech.L3) @ v) - M0)
    return vdd, _moment(mech, theta2, v, vd, vdd, linear, damping)[1]


def joint_forces(mech: Mechanism, theta2: float, v, vd, vdd, linear: bool = False):
    """(F23x, F23y, F43x, F43y) [N] for given deflections, rates and accelerations.

    Parameters
    ----------
    mech : Mechanism
        The case; its Rayleigh damping forces (``damping_forces``) enter the balances.
    theta2 : float
        Crank angle [rad].
    v, vd, vdd : array_like, shape (n,)
        Deflections [m], rates [m/s] and accelerations [m/s^2].
    linear : bool
        The linearised variant if True.

    Returns
    -------
    tuple of float
        F23x, F23y (on the coupler by the crank at A), F43x, F43y (by the slider at B),
        coupler frame [N].
    """
    vd = np.asarray(vd, float)
    damped = mech.rayleigh_alpha != 0.0 or mech.rayleigh_beta != 0.0
    damping = damping_forces(mech, vd) if damped else None
    return _moment(mech, theta2, np.asarray(v, float), vd, np.asarray(vdd, float), linear, damping)[
        1
    ]


def first_order_rhs(mech: Mechanism, nonlinear: bool = True):
    """f(t, y) for y = (v, dv), for scipy.integrate.solve_ivp.

    Parameters
    ----------
    mech : Mechanism
        The case.
    nonlinear : bool
        All terms, or the linearised variant.

    Returns
    -------
    callable
        ``f(t, y)``: t [s] from theta2 = 0, y = (v [m], dv [m/s]) of shape (2n,);
        returns (dv, ddv) of shape (2n,).
    """
    n = mech.n_masses

    def f(t, y):
        """dy/dt = (dv, ddv) at time t [s], by ``accelerations``."""
        vdd, _ = accelerations(mech, mech.omega2 * t, y[:n], y[n:], linear=not nonlinear)
        return np.concatenate([y[n:], vdd])

    return f
