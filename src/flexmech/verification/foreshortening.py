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
(checked against ``reference`` in ``tests/test_foreshortening.py``). Undamped; slow by
design: O(n^3) an evaluation.
"""

from __future__ import annotations

import numpy as np

from ..model.lumped import highest_frequency
from ..model.mechanism import Mechanism
from .reference import difference_matrix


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


def kinematics(mech: Mechanism, theta2: float, v, vd, vdd, foreshortening: bool = True):
    """Chord, coupler angle and the accelerations of the masses and of B, chord frame.

    Parameters
    ----------
    mech : Mechanism
        The case.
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
        and j [m/s^2]; ``aBx``, ``aBy`` (k,): those of B [m/s^2].
    """
    n, L2, L3, w2 = mech.n_masses, mech.L2, mech.L3, mech.omega2
    x = _nodes(n, L3)
    k = vdd.shape[1]
    if foreshortening:
        u, ud, udd = _axial(np.diff(x)[:, None], v, vd, vdd)
    else:
        u = ud = udd = np.zeros((n + 1, k))
    c, cd, cdd = L3 - u[-1], -ud[-1], -udd[-1]
    # Loop closure with the chord c (Y of A + c i = e, the slider's line) and its first
    # two time derivatives.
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
    }


def positions(mech: Mechanism, theta2: float, v, foreshortening: bool = True):
    """Where the masses and B are, in the fixed frame, from the loop closure alone.

    Parameters
    ----------
    mech : Mechanism
        The case.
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

    Parameters
    ----------
    mech : Mechanism
        The case.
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
        The case (undamped).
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
        The case.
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
        The case (undamped); n_masses must be odd (the midpoint is the middle mass).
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
