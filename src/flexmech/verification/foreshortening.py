"""The lumped coupler that keeps its length: a dense reference of the foreshortening model.

The thesis model (``reference``) keeps the chord A-B at the coupler's length L3 while the
coupler bends. A bent inextensible coupler is shorter between its pins, by

    delta = 1/2 int_0^L3 v'^2 dx,

and each material point x moves towards A by u(x) = 1/2 int_0^x v'^2. Here both are
taken in, in the free-body equations of the thesis itself, written out literally:

- the chord c = L3 - delta closes the loop, L2 sin theta2 + c sin theta3 = e (the
  slider's offset), so theta3, omega3 and alpha3 follow the deformed coupler and depend on
  dc/dt, d2c/dt2;
- mass i sits at (X_i, v_i) = (x_i - u_i, v_i) in the chord frame, and its acceleration
  carries the relative terms -d2u_i/dt2 (axial) and -2 omega3 du_i/dt (Coriolis);
- the slider at B = (c, 0) has the acceleration of that point;
- the moment arms of the joint forces and of the D'Alembert forces are the deformed
  positions.

u, delta and their rates are those of the piecewise-linear deflection through the nodes
0, x_1..x_n, L3 (the nodes of the difference formula 2.82). d2u/dt2 and d2delta/dt2 hold
the unknown accelerations; the residual EI (d2v/dx2)_i - M_i is affine in them, so it is
assembled column by column and solved densely, which solves that coupling exactly.
The curvature stays the difference 2.82 in the material coordinate: its geometric
correction is of relative order v'^2 (1e-4 here) with no frequency factor, while the
terms kept above grow with (omega1/omega2)^2.

With ``foreshortening=False`` every u and delta is zero and this is the thesis model
(checked against ``reference`` in ``tests/test_fidelity.py``; the four-bar's in
``tests/test_four_bar_foreshortening_reference.py``). Undamped; slow by design: O(n^3)
an evaluation.

The four-bar (``FourBar`` with a rigid rocker, ``rocker_n_masses == 0``) takes the same
coupler; only the loop and the condition at B change, to the rocker's, as in
``reference._four_bar_state`` with c in the place of L3:

- the loop L2 e2 + c e3 = L1 + L4 e4 (e_k = e^{i theta_k}): B is where the circle of radius
  c about A meets the circle of radius L4 about O4 = (L1, 0), on the branch's side of the
  line A -> O4; its first time derivative, with c now a function of time,

      dc/dt e3 + c omega3 perp(e3) - L4 omega4 perp(e4) = -L2 omega2 perp(e2),

  (d e_k/dt = omega_k perp(e_k), perp a +90 degree turn), is linear in (omega3, omega4)
  with the matrix J = [c perp(e3), -L4 perp(e4)]; the second, with omega2 constant and
  d perp(e)/dt = -omega e,

      J (alpha3, alpha4) = L2 omega2^2 e2 + c omega3^2 e3 - L4 omega4^2 e4
                           - d2c/dt2 e3 - 2 (dc/dt) omega3 perp(e3),

  the same J. The chord's terms: d/dt (dc/dt e3) = d2c/dt2 e3 + dc/dt omega3 perp(e3),
  and d/dt (c omega3 perp(e3)) holds another dc/dt omega3 perp(e3), together the
  Coriolis term 2 (dc/dt) omega3 perp(e3), moved to the right. d2c/dt2 holds vdd, so
  alpha3 and alpha4 are affine in vdd;
- the masses' accelerations are the slider-crank's: they depend on the chord frame's
  rates only, wherever its far end is held;
- at B the rocker (rigid, pinned at O4, no gravity) balances its moments about O4:
  I4 alpha4 = (L4 e4 x F34)_z = L4 (F34 . n4), n4 = perp(e4), and F34 = -F43 gives the
  condition F43 . n4 = -I4 alpha4 / L4 on the force the coupler gets at B, in the place
  of the slider's F43 . X = -M4 a_BX.
"""

from __future__ import annotations

import numpy as np

from ..errors import ParameterError
from ..model.four_bar import BRANCHES, FourBar
from ..model.lumped import highest_frequency
from ..model.mechanism import Mechanism
from .reference import difference_matrix

#: Turns a vector +90 degrees (perp).
_PERP = np.array([[0.0, -1.0], [1.0, 0.0]])


def _nodes(n: int, L3: float) -> np.ndarray:
    return np.concatenate([[0.0], (2.0 * np.arange(1, n + 1) - 1.0) * L3 / (2 * n), [L3]])


def _axial(h, v, vd, vdd):
    """u, du/dt, d2u/dt2 at the masses and at B (last entry: delta and its rates) [m]."""
    pad = np.zeros((1,) + v.shape[1:])
    s, sd, sdd = (np.diff(np.concatenate([pad, q, pad]), axis=0) / h for q in (v, vd, vdd))
    u = np.cumsum(0.5 * h * s * s, axis=0)
    ud = np.cumsum(h * s * sd, axis=0)
    udd = np.cumsum(h * (sd * sd + s * sdd), axis=0)
    return u, ud, udd


def _check_linkage(mech: Mechanism) -> None:
    """Refuse what this reference does not model: an elastic rocker, a rigid coupler."""
    if isinstance(mech, FourBar) and (mech.rocker_elastic or mech.n_masses < 1):
        raise ParameterError(
            f"rocker_n_masses = {mech.rocker_n_masses}, n_masses = {mech.n_masses} is not "
            "allowed here: the foreshortening reference takes a four-bar with an elastic "
            "coupler (n_masses >= 1) and a rigid rocker (rocker_n_masses = 0; an elastic "
            "rocker's is verification.four_bar_elastic_foreshortening)"
        )


def _four_bar_loop(mech: FourBar, theta2: float, c, cd, cdd):
    """The four-bar's loop closed with the chord c, and its rates (module docstring).

    Returns cos, sin of theta3 and theta4, omega3, omega4, alpha3, alpha4, each (k,): one
    per column of the chord c [m], dc/dt [m/s] and d2c/dt2 [m/s^2]. B is where the
    circles about A (radius c) and O4 (radius L4) meet: at a = (c^2 - L4^2 + d^2)/(2 d)
    along the unit vector from A to O4 (d = |O4 - A|) and h = sqrt(c^2 - a^2) off it, to
    the left for the open branch; the loop's derivatives are two 2x2 solves a column.
    """
    L1, L2, _, L4 = mech.lengths
    w2 = mech.omega2
    e2 = np.array([np.cos(theta2), np.sin(theta2)])
    A = L2 * e2
    D = np.array([L1, 0.0]) - A
    d = np.hypot(*D)
    a = (c * c - L4**2 + d * d) / (2.0 * d)
    h = np.sqrt(c * c - a * a)
    B = A[:, None] + np.outer(D / d, a) + BRANCHES[mech.branch] * np.outer(_PERP @ D / d, h)
    th3 = np.arctan2(B[1] - A[1], B[0] - A[0])
    th4 = np.arctan2(B[1], B[0] - L1)
    c3, s3, c4, s4 = np.cos(th3), np.sin(th3), np.cos(th4), np.sin(th4)
    # J = [c perp(e3), -L4 perp(e4)], one per column: perp(e) = (-sin, cos).
    J = np.empty((c.shape[0], 2, 2))
    J[:, 0, 0], J[:, 1, 0] = -c * s3, c * c3
    J[:, 0, 1], J[:, 1, 1] = L4 * s4, -L4 * c4
    pe2 = _PERP @ e2
    rhs = np.stack([-L2 * w2 * pe2[0] - cd * c3, -L2 * w2 * pe2[1] - cd * s3], axis=1)
    om3, om4 = np.linalg.solve(J, rhs[:, :, None])[:, :, 0].T
    # d/dt of the rates' equation: the centripetal terms, the chord's -d2c/dt2 e3 and
    # its Coriolis -2 (dc/dt) omega3 perp(e3) = 2 (dc/dt) omega3 (s3, -c3).
    rx = L2 * w2**2 * e2[0] + c * om3**2 * c3 - L4 * om4**2 * c4 - cdd * c3 + 2.0 * cd * om3 * s3
    ry = L2 * w2**2 * e2[1] + c * om3**2 * s3 - L4 * om4**2 * s4 - cdd * s3 - 2.0 * cd * om3 * c3
    al3, al4 = np.linalg.solve(J, np.stack([rx, ry], axis=1)[:, :, None])[:, :, 0].T
    return c3, s3, c4, s4, om3, om4, al3, al4


def kinematics(mech: Mechanism, theta2: float, v, vd, vdd, foreshortening: bool = True):
    """Chord, coupler angle and the accelerations of the masses and of B, chord frame.

    The masses' accelerations, a = a_A + alpha3 k x r - omega3^2 r + 2 omega3 k x dr_rel
    + ddr_rel with r = X i + v j from A and dr_rel = -du/dt i + dv/dt j, hold for both
    linkages: only theta3's rates, from the loop closed with the chord c, differ (the
    slider's line Y = e, or the rocker's circle about O4; module docstring).

    Parameters
    ----------
    mech : Mechanism
        The case: a slider-crank, or a ``FourBar`` with a rigid rocker.
    theta2 : float
        Crank angle [rad].
    v, vd, vdd : ndarray, shape (n, k)
        k columns of deflections [m], rates [m/s] and accelerations [m/s^2].
    foreshortening : bool
        Take the chord's shortening and the masses' axial motion in (True), or keep the
        chord at L3 (the thesis model).

    Returns
    -------
    dict of ndarray
        ``X`` (n, k): positions along the chord [m]; ``c``, ``sin3``, ``cos3``, ``omega3``,
        ``alpha3`` (k,): chord [m], sine and cosine of theta3, its rate [rad/s] and
        acceleration [rad/s^2]; ``ax``, ``ay`` (n, k): accelerations of the masses along i
        and j [m/s^2]; ``aBx``, ``aBy`` (k,): those of B [m/s^2]; ``cd``, ``cdd`` (k,):
        dc/dt [m/s], d2c/dt2 [m/s^2]; ``Xd`` (n, k): dX/dt = -du/dt [m/s]. A four-bar
        adds ``sin4``, ``cos4``, ``omega4``, ``alpha4`` (k,): the rocker's angle theta4
        (of B - O4), its rate [rad/s] and acceleration [rad/s^2].

    Raises
    ------
    ValueError
        For a four-bar with an elastic rocker or a rigid coupler.
    """
    _check_linkage(mech)
    n, L2, L3, w2 = mech.n_masses, mech.L2, mech.L3, mech.omega2
    x = _nodes(n, L3)
    k = vdd.shape[1]
    if foreshortening:
        u, ud, udd = _axial(np.diff(x)[:, None], v, vd, vdd)
    else:
        u = ud = udd = np.zeros((n + 1, k))
    c, cd, cdd = L3 - u[-1], -ud[-1], -udd[-1]
    rocker = {}
    if isinstance(mech, FourBar):
        c3, s3, c4, s4, om3, om4, al3, al4 = _four_bar_loop(mech, theta2, c, cd, cdd)
        rocker = {"sin4": s4, "cos4": c4, "omega4": om4, "alpha4": al4}
    else:
        # Loop closure with the chord c (Y of A + c i = e, the slider's line) and its
        # first two time derivatives.
        s3 = (mech.e - L2 * np.sin(theta2)) / c
        c3 = np.sqrt(1.0 - s3 * s3)
        om3 = -(L2 * w2 * np.cos(theta2) + cd * s3) / (c * c3)
        al3 = (L2 * w2**2 * np.sin(theta2) + c * om3**2 * s3 - 2.0 * cd * om3 * c3 - cdd * s3) / (
            c * c3
        )
    # Crank pin acceleration, projected on the chord frame (i at theta3, j = k x i).
    aAX, aAY = -L2 * w2**2 * np.cos(theta2), -L2 * w2**2 * np.sin(theta2)
    aAx, aAy = aAX * c3 + aAY * s3, -aAX * s3 + aAY * c3
    X = x[1:-1, None] - u[:-1]
    # a = a_A + alpha3 k x r - omega3^2 r + 2 omega3 k x dr_rel + ddr_rel, r = X i + v j.
    return {
        "X": X,
        "c": c,
        "sin3": s3,
        "cos3": c3,
        "omega3": om3,
        "alpha3": al3,
        "ax": aAx - al3 * v - om3**2 * X - 2.0 * om3 * vd - udd[:-1],
        "ay": aAy + al3 * X - om3**2 * v - 2.0 * om3 * ud[:-1] + vdd,
        "aBx": aAx + cdd - c * om3**2,
        "aBy": aAy + c * al3 + 2.0 * cd * om3,
        "cd": cd,
        "cdd": cdd,
        "Xd": -ud[:-1],
        **rocker,
    }


def positions(mech: Mechanism, theta2: float, v, foreshortening: bool = True):
    """Where the masses and B are, in the fixed frame, from the loop closure alone.

    A = L2 e2, B = A + c e3 (for a four-bar also O4 + L4 e4), mass i at A + X_i e3 +
    v_i perp(e3): the chord frame of ``kinematics`` placed on the crank pin.

    Parameters
    ----------
    mech : Mechanism
        The case: a slider-crank, or a ``FourBar`` with a rigid rocker.
    theta2 : float
        Crank angle [rad].
    v : ndarray, shape (n,)
        Deflections [m].
    foreshortening : bool
        The deformed chord (True) or the chord at L3.

    Returns
    -------
    masses : ndarray, shape (n, 2)
        (X, Y) of each mass [m].
    B : ndarray, shape (2,)
        (X, Y) of the pin B [m].
    """
    zero = np.zeros((v.shape[0], 1))
    kin = kinematics(mech, theta2, v[:, None], zero, zero, foreshortening)
    A = mech.L2 * np.array([np.cos(theta2), np.sin(theta2)])
    ei = np.array([kin["cos3"][0], kin["sin3"][0]])
    ej = np.array([-ei[1], ei[0]])
    masses = A + kin["X"][:, :1] * ei + v[:, None] * ej
    return masses, A + kin["c"][0] * ei


def residual(
    mech: Mechanism, theta2: float, v, vd, vdd, foreshortening: bool = True, forces: bool = False
):
    """EI (d2v/dx2)_i - M_i of the lumped coupler, for trial accelerations ``vdd``.

    The coupler's balances with its D'Alembert forces D = -m a: moments about A give
    F43y (B at (c, 0)); the body at B gives F43x: the slider's F43_X = -M4 a_BX, or the
    rocker's moment balance about O4, F43 . n4 = -I4 alpha4 / L4 with n4 in the chord
    frame (n4 . i, n4 . j) = (sin(theta3 - theta4), cos(theta3 - theta4)), so that
    F43x = (-I4 alpha4 / L4 - F43y cos(theta3 - theta4)) / sin(theta3 - theta4) (the
    divisor vanishes only at a toggle, which ``FourBar`` refuses); the forces' sum gives
    F23; the left part's moments about the cut give M_i.

    Parameters
    ----------
    mech : Mechanism
        The case: a slider-crank, or a ``FourBar`` with a rigid rocker.
    theta2 : float
        Crank angle [rad].
    v, vd : ndarray, shape (n,)
        Deflections from the chord [m] and their rates [m/s].
    vdd : ndarray, shape (n, k)
        k trial accelerations [m/s^2], one per column.
    foreshortening : bool
        Take the chord's shortening and the masses' axial motion in (True), or keep the
        chord at L3 (the thesis model).
    forces : bool
        Also return the joint forces of each trial.

    Returns
    -------
    ndarray, shape (n, k)
        The residual of the moment equation [N m] for each trial; zero for the solution.
    tuple of 4 ndarray, shape (k,)
        Only with ``forces``: F23_x, F23_y, F43_x, F43_y on the coupler in the chord frame
        [N] of each trial.
    """
    n = mech.n_masses
    m = mech.M3 / n
    k = vdd.shape[1]
    V, VD = np.repeat(v[:, None], k, axis=1), np.repeat(vd[:, None], k, axis=1)
    kin = kinematics(mech, theta2, V, VD, vdd, foreshortening)
    X, c, s3, c3 = kin["X"], kin["c"], kin["sin3"], kin["cos3"]
    Dx, Dy = -m * kin["ax"], -m * kin["ay"]
    if isinstance(mech, FourBar):
        F43y = -np.sum(X * Dy - V * Dx, axis=0) / c  # moments about A, B at (c, 0)
        # The rocker about O4: F43 . n4 = -I4 alpha4 / L4, n4 in the chord frame.
        s4, c4 = kin["sin4"], kin["cos4"]
        n4x, n4y = s3 * c4 - c3 * s4, c3 * c4 + s3 * s4
        F43x = (-mech.I4 * kin["alpha4"] / mech.lengths[3] - F43y * n4y) / n4x
    else:
        # The slider at B: F43_X = -M4 a_BX, the force on the coupler along X.
        F43X = -mech.M4 * (kin["aBx"] * c3 - kin["aBy"] * s3)
        F43y = -np.sum(X * Dy - V * Dx, axis=0) / c  # moments about A, B at (c, 0)
        F43x = F43X / c3 + F43y * s3 / c3  # F43_X = F43x cos - F43y sin
    F23x, F23y = -F43x - np.sum(Dx, axis=0), -F43y - np.sum(Dy, axis=0)
    # 2.78 at the deformed positions: sum_{j<=i} (X_i - X_j) D_yj - (v_i - v_j) D_xj, split
    # into running sums over j <= i.
    M = (
        F23y * X
        - F23x * V
        + X * np.cumsum(Dy, axis=0)
        - np.cumsum(X * Dy, axis=0)
        - V * np.cumsum(Dx, axis=0)
        + np.cumsum(V * Dx, axis=0)
    )
    curvature = difference_matrix(n, mech.L3) @ v
    if forces:
        return mech.EI * curvature[:, None] - M, (F23x, F23y, F43x, F43y)
    return mech.EI * curvature[:, None] - M


def accelerations(mech: Mechanism, theta2: float, v, vd, foreshortening: bool = True):
    """ddv of the lumped coupler by a dense solve of its affine moment residual.

    Parameters
    ----------
    mech : Mechanism
        The case (undamped): a slider-crank, or a ``FourBar`` with a rigid rocker.
    theta2 : float
        Crank angle [rad].
    v, vd : array_like, shape (n,)
        Deflections [m] and their rates [m/s].
    foreshortening : bool
        The foreshortening model (True) or the thesis model.

    Returns
    -------
    ndarray, shape (n,)
        Accelerations [m/s^2].
    """
    v, vd = np.asarray(v, dtype=float), np.asarray(vd, dtype=float)
    n = v.shape[0]
    # The residual is affine in vdd: its value at 0 and its columns from unit trials (a
    # large trial, so that the rounding of the value at 0 does not enter the columns).
    big = 1e6
    trials = np.concatenate([np.zeros((n, 1)), big * np.eye(n)], axis=1)
    R = residual(mech, theta2, v, vd, trials, foreshortening)
    A = (R[:, 1:] - R[:, :1]) / big
    return np.linalg.solve(A, -R[:, 0])


def first_order_rhs(mech: Mechanism, foreshortening: bool = True):
    """f(t, y) for y = (v, dv), for scipy.integrate.solve_ivp.

    Parameters
    ----------
    mech : Mechanism
        The case: a slider-crank, or a ``FourBar`` with a rigid rocker.
    foreshortening : bool
        The foreshortening model (True) or the thesis model.

    Returns
    -------
    callable
        ``f(t, y)``: t [s] from theta2 = 0, y = (v [m], dv [m/s]) of shape (2n,);
        returns (dv, ddv) of shape (2n,).
    """
    n = mech.n_masses

    def f(t, y):
        """dy/dt = (dv, ddv) at time t [s], by ``accelerations``."""
        vdd = accelerations(mech, mech.omega2 * t, y[:n], y[n:], foreshortening)
        return np.concatenate([y[n:], vdd])

    return f


def midpoint_history(
    mech: Mechanism, cycles: int = 2, samples_per_cycle: int = 360, foreshortening: bool = True
):
    """The midpoint deflection over whole crank revolutions, by classical RK4 in numpy.

    The start of ``flexmech.simulate``: theta2 = 0, v = dv = 0. The step is the sample
    interval cut into equal parts no longer than 1/omega_max (omega_max the highest
    lumped frequency at rest), a third of RK4's stability limit 2.83/omega_max.

    Parameters
    ----------
    mech : Mechanism
        The case (undamped): a slider-crank, or a ``FourBar`` with a rigid rocker;
        n_masses must be odd (the midpoint is the middle mass).
    cycles : int
        Crank revolutions.
    samples_per_cycle : int
        Samples per revolution.
    foreshortening : bool
        The foreshortening model (True) or the thesis model.

    Returns
    -------
    theta2 : ndarray, shape (cycles * samples_per_cycle + 1,)
        Crank angles of the samples [rad].
    v_mid : ndarray, same shape
        Midpoint deflection [m].
    """
    _check_linkage(mech)
    n = mech.n_masses
    if n % 2 == 0:
        raise ValueError(f"n_masses = {n} is not allowed here: the midpoint needs an odd n")
    period = 2.0 * np.pi / mech.omega2
    sub = int(np.ceil(period / samples_per_cycle * highest_frequency(mech)))
    h = period / samples_per_cycle / sub
    f = first_order_rhs(mech, foreshortening)
    y, t = np.zeros(2 * n), 0.0
    out = np.empty(cycles * samples_per_cycle + 1)
    out[0] = 0.0
    for k in range(1, out.shape[0]):
        for _ in range(sub):
            k1 = f(t, y)
            k2 = f(t + h / 2, y + h / 2 * k1)
            k3 = f(t + h / 2, y + h / 2 * k2)
            k4 = f(t + h, y + h * k3)
            y = y + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
            t += h
        out[k] = y[n // 2]
    return np.linspace(0.0, 2.0 * np.pi * cycles, out.shape[0]), out
