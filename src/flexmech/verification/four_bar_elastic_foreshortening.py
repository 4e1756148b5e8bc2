"""Dense reference of the foreshortening model of the four-bar with BOTH links elastic.

``four_bar_elastic`` is the thesis model of this linkage: the coupler A -> B (n3 masses,
deflections v along its chord frame's j axis) and the rocker O4 -> B (n4 masses,
deflections w along its own chord frame's j axis) bend while their chords keep the
lengths L3 and L4. Here each link is treated as ``foreshortening`` treats the coupler:
a bent inextensible link is shorter between its pins, by

    delta = 1/2 int_0^L q'^2 dx          (q = v on the coupler, w on the rocker),

and its material point x sits u(x) = 1/2 int_0^x q'^2 nearer its first pin (A, O4). u,
delta and their rates are those of the piecewise-linear deflection through the nodes 0,
x_1..x_n, L of the difference formula 2.82 (q = 0 at both pins), h_k the length and s_k
the slope of segment k = 1..n + 1, the one from node k - 1 to node k (node 0 the first
pin), so that segments 1..i lie between the first pin and mass i:

    u_i = 1/2 sum_{k<=i} h_k s_k^2,   du_i/dt = sum_{k<=i} h_k s_k ds_k/dt,
    d2u_i/dt2 = sum_{k<=i} h_k ((ds_k/dt)^2 + s_k d2s_k/dt2),

delta the same sum over all n + 1 segments. So, with the chords c3 = L3 - delta3(v) and
c4 = L4 - delta4(w):

- the loop closes on the chords, L2 e2 + c3 e3 = L1 + c4 e4 (O2 at the origin, O4 at
  (L1, 0), e_k = e^{i theta_k}): B is where the circle of radius c3 about A meets the
  circle of radius c4 about O4, on the branch's side of the line A -> O4;
- its first time derivative, with both chords functions of time,

      c3 omega3 perp(e3) - c4 omega4 perp(e4) = -L2 omega2 perp(e2) - dc3/dt e3 + dc4/dt e4,

  (d e_k/dt = omega_k perp(e_k), perp a +90 degree turn) is linear in (omega3, omega4)
  with the matrix J = [c3 perp(e3), -c4 perp(e4)]; the second, with omega2 constant,

      J (alpha3, alpha4) = L2 omega2^2 e2 + c3 omega3^2 e3 - c4 omega4^2 e4
                           - d2c3/dt2 e3 - 2 (dc3/dt) omega3 perp(e3)
                           + d2c4/dt2 e4 + 2 (dc4/dt) omega4 perp(e4),

  the same J: d2/dt2 (c e) = d2c/dt2 e + 2 (dc/dt) omega perp(e) + c alpha perp(e)
  - c omega^2 e for each chord. d2c_k/dt2 = -d2delta_k/dt2 holds the unknown
  accelerations of link k, so alpha3 and alpha4 are affine in (vdd, wdd);
- mass i of a link sits at (X_i, q_i) = (x_i - u_i, q_i) in its chord frame, and its
  acceleration, a = a_0 + alpha k x r - omega^2 r + 2 omega k x dr_rel + ddr_rel with
  r = X i + q j and dr_rel = -du/dt i + dq/dt j, carries the relative terms -d2u_i/dt2
  (axial) and -2 omega du_i/dt (Coriolis):

      a_x = a_0x - alpha q_i - omega^2 X_i - 2 omega dq_i/dt - d2u_i/dt2,
      a_y = a_0y + alpha X_i - omega^2 q_i - 2 omega du_i/dt + d2q_i/dt2,

  a_0 the crank pin's acceleration -L2 omega2^2 e2 for the coupler (origin A), zero for
  the rocker (origin O4, fixed);
- B sits at (c3, 0) in the coupler's frame and (c4, 0) in the rocker's; every moment arm
  is a deformed position.

The balances are those of ``four_bar_elastic`` (docs/elastic_rocker.md, (R7)-(R14)) with
x_i -> X_i and L -> c in every moment arm. The pin B is massless and moment-free: the
force P on the coupler by the rocker there (global) is minus the rocker's, F34 = -F43.
The unknowns are the n3 + n4 deflection accelerations and P; the equations are the
bending equation EI (K q)_i = M_i of each link cut at each station (M_i the moment of
the forces on the part between the first pin and the cut, 2.78 at the deformed
positions: M_i = F_y X_i - F_x q_i + sum_{j<=i} [(X_i - X_j) D_yj - (q_i - q_j) D_xj], F the
force at the first pin, D = -m a) and each link's moment balance about its first pin,
c3 F43_y + sum (X_i D_yi - v_i D_xi) = 0 and c4 F34_y + sum (Xi_j E_yj - w_j E_xj) = 0.
All are affine in the unknowns; the matrix is taken column by column and solved densely
(no lagging). The curvature stays the difference 2.82 in the material coordinate (as in
``foreshortening``).

With ``foreshortening=False`` every u and delta is zero and this is the thesis model of
``four_bar_elastic`` (its nonlinear variant), to rounding: the tests
(``tests/test_four_bar_elastic_foreshortening_reference.py``) check that, the loop, the
rates against differences of the positions, the balances, the power and the stiff-rocker
limit (the rigid-rocker ``foreshortening`` reference). The crank is rigid and massless,
driven at constant omega2; no gravity; no damping. It imports nothing of the kernels.
Slow by design: O((n3 + n4)^3) an evaluation.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..errors import ParameterError
from ..model.checks import real
from ..model.four_bar import BRANCHES, FourBar
from .four_bar_elastic import Chords, ElasticRocker, JointForces, stations, with_crank
from .reference import difference_matrix

#: Turns a vector +90 degrees (perp).
_PERP = np.array([[0.0, -1.0], [1.0, 0.0]])


class DeformedChords(NamedTuple):
    """The loop closed on the deformed chords at one state (global frame, SI units).

    The fields of ``four_bar_elastic.Chords`` (the same meanings, now for the chords of
    lengths c3, c4: ``e3``, ``j3`` the coupler frame's axes, i from A to B; ``e4``, ``j4``
    the rocker frame's, i from O4 to B; ``aA`` the crank pin's acceleration), and each
    chord's length [m], its rate [m/s] and its second derivative [m/s^2].
    """

    theta2: float
    omega2: float
    A: np.ndarray
    B: np.ndarray
    O4: np.ndarray
    theta3: float
    omega3: float
    alpha3: float
    theta4: float
    omega4: float
    alpha4: float
    aA: np.ndarray
    e3: np.ndarray
    j3: np.ndarray
    e4: np.ndarray
    j4: np.ndarray
    c3: float
    c3_rate: float
    c3_acceleration: float
    c4: float
    c4_rate: float
    c4_acceleration: float

    def as_chords(self) -> Chords:
        """The fields that ``four_bar_elastic.Chords`` has, as one (for ``with_crank``).

        Returns
        -------
        Chords
            The deformed chords' positions, rates and accelerations.
        """
        return Chords(**{name: getattr(self, name) for name in Chords._fields})


class _Link(NamedTuple):
    """One elastic link's data in its chord frame."""

    L: float  # length [m]
    m: float  # each mass [kg]
    EI: float  # [N m^2]
    x: np.ndarray  # stations [m]
    h: np.ndarray  # node spacings, n + 1 [m]
    K: np.ndarray  # difference matrix 2.82 [1/m^2]


def _link(n: int, L: float, m: float, EI: float) -> _Link:
    x = stations(n, L)
    return _Link(L, m, EI, x, np.diff(np.concatenate([[0.0], x, [L]])), difference_matrix(n, L))


def rocker_of(mech: FourBar) -> ElasticRocker:
    """The ``ElasticRocker`` that a ``FourBar`` with ``rocker_n_masses`` >= 1 describes.

    Parameters
    ----------
    mech : FourBar
        The linkage; its ``rocker_*`` fields left None are the coupler's.

    Returns
    -------
    ElasticRocker
        n4, E4, rho4, b4, h4, every field set.

    Raises
    ------
    ParameterError
        If the rocker is rigid.
    """
    beam = mech.rocker_beam()
    return ElasticRocker(n_masses=beam.n_masses, E=beam.E, rho=beam.rho, b=beam.b, h=beam.h)


def _links(mech: FourBar, rocker: ElasticRocker) -> tuple[_Link, _Link]:
    """The coupler's and the rocker's ``_Link``, after refusing what is not modelled."""
    if not isinstance(mech, FourBar) or mech.n_masses < 1 or not mech.rocker_elastic:
        n3 = getattr(mech, "n_masses", None)
        n4 = getattr(mech, "rocker_n_masses", None)
        raise ParameterError(
            f"n_masses = {n3}, rocker_n_masses = {n4} is not allowed here: the four-bar "
            "foreshortening reference with an elastic rocker takes a FourBar whose coupler "
            "and rocker are both elastic (n_masses >= 1, rocker_n_masses >= 1)"
        )
    if mech.rayleigh_alpha != 0.0 or mech.rayleigh_beta != 0.0:
        raise ParameterError(
            "the elastic four-bar's foreshortening reference has no damping: give "
            "rayleigh_alpha = rayleigh_beta = 0"
        )
    given = rocker.resolve(mech)
    if given != rocker_of(mech):
        raise ParameterError(
            f"the rocker {given} is not the FourBar's own, {rocker_of(mech)}: give the same "
            "rocker_n_masses, rocker_E, rocker_rho, rocker_b, rocker_h (rocker_of(mech))"
        )
    n3, n4, L4 = mech.n_masses, given.n_masses, mech.lengths[3]
    coupler = _link(n3, mech.L3, mech.M3 / n3, mech.EI)
    rock = _link(n4, L4, given.mass_per_length * L4 / n4, given.EI)
    return coupler, rock


def _slopes(h: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Slopes (n + 1, k) of the piecewise-linear q (n, k) with q = 0 at both pins."""
    pad = np.zeros((1, q.shape[1]))
    return np.diff(np.concatenate([pad, q, pad]), axis=0) / h[:, None]


def _shortening(h, q, qd, qdd):
    """u, du/dt, d2u/dt2 at the masses (n, k) and delta, its rates (k,), for columns
    q, qd (n, 1) or (n, k) and qdd (n, k)."""
    s, sd, sdd = _slopes(h, q), _slopes(h, qd), _slopes(h, qdd)
    H = h[:, None]
    u = np.cumsum(0.5 * H * s * s, axis=0)
    ud = np.cumsum(H * s * sd, axis=0)
    udd = np.cumsum(H * (sd * sd + s * sdd), axis=0)
    return u[:-1], ud[:-1], udd[:-1], u[-1], ud[-1], udd[-1]


def shortening(n: int, L: float, q, qd, qdd):
    """How much a bent inextensible link is shortened: u_i at its masses, delta at its
    far pin, and their first two time derivatives (module docstring).

    Parameters
    ----------
    n : int
        Number of masses of the link.
    L : float
        The link's length [m].
    q, qd, qdd : array_like, shape (n,)
        Deflections [m], their rates [m/s] and accelerations [m/s^2].

    Returns
    -------
    u, ud, udd : ndarray, shape (n,)
        Axial shift of each mass towards the first pin [m], its rate [m/s] and its
        second derivative [m/s^2].
    delta, deltad, deltadd : float
        The chord's shortening L - c [m] and its two derivatives [m/s], [m/s^2].
    """
    nodes = np.concatenate([[0.0], stations(n, L), [L]])
    cols = (np.asarray(a, float).reshape(n, 1) for a in (q, qd, qdd))
    u, ud, udd, d, dd, ddd = _shortening(np.diff(nodes), *cols)
    return u[:, 0], ud[:, 0], udd[:, 0], float(d[0]), float(dd[0]), float(ddd[0])


def _loop(mech: FourBar, theta2, w2, c3, c3d, c3dd, c4, c4d, c4dd) -> dict:
    """The loop closed with the chords c3, c4 (scalars; their rates scalars, their second
    derivatives (k,), one per column): positions, angles, rates, accelerations (k,)."""
    L1, L2 = mech.lengths[0], mech.lengths[1]
    e2 = np.array([np.cos(theta2), np.sin(theta2)])
    A, O4 = L2 * e2, np.array([L1, 0.0])
    D = O4 - A
    d = float(np.hypot(D[0], D[1]))
    gamma = np.arccos((c3 * c3 + d * d - c4 * c4) / (2.0 * c3 * d))  # the angle at A
    th3 = float(np.arctan2(D[1], D[0]) + BRANCHES[mech.branch] * gamma)
    e3 = np.array([np.cos(th3), np.sin(th3)])
    B = A + c3 * e3
    th4 = float(np.arctan2(B[1] - O4[1], B[0] - O4[0]))
    e4 = np.array([np.cos(th4), np.sin(th4)])
    j2, j3, j4 = _PERP @ e2, _PERP @ e3, _PERP @ e4
    J = np.column_stack([c3 * j3, -c4 * j4])
    om3, om4 = np.linalg.solve(J, -L2 * w2 * j2 - c3d * e3 + c4d * e4)
    known = (
        L2 * w2**2 * e2
        + c3 * om3**2 * e3
        - c4 * om4**2 * e4
        - 2.0 * c3d * om3 * j3
        + 2.0 * c4d * om4 * j4
    )
    rhs = known[:, None] - np.outer(e3, c3dd) + np.outer(e4, c4dd)
    al3, al4 = np.linalg.solve(J, rhs)
    return dict(
        A=A, B=B, O4=O4, theta3=th3, theta4=th4, e3=e3, j3=j3, e4=e4, j4=j4,
        omega3=float(om3), omega4=float(om4), alpha3=al3, alpha4=al4, aA=-L2 * w2**2 * e2,
        c3=c3, c3d=c3d, c3dd=c3dd, c4=c4, c4d=c4d, c4dd=c4dd,
    )  # fmt: skip


def _evaluate(mech, links, theta2, w2, v, vd, w, wd, vdd, wdd, P, foreshortening):
    """Everything at the state (v, vd: (n3, 1); w, wd: (n4, 1)) for k columns of trial
    unknowns vdd (n3, k), wdd (n4, k), P (2, k): the loop, the masses' positions and
    accelerations in their chord frames, the D'Alembert and joint forces (link frames),
    the cut moments and the moments about the first pins."""
    cp, rk = links
    k = vdd.shape[1]
    if foreshortening:
        u3, ud3, udd3, d3, dd3, ddd3 = _shortening(cp.h, v, vd, vdd)
        u4, ud4, udd4, d4, dd4, ddd4 = _shortening(rk.h, w, wd, wdd)
    else:
        u3, ud3, udd3 = np.zeros((cp.x.size, 1)), np.zeros((cp.x.size, 1)), np.zeros_like(vdd)
        u4, ud4, udd4 = np.zeros((rk.x.size, 1)), np.zeros((rk.x.size, 1)), np.zeros_like(wdd)
        d3 = dd3 = d4 = dd4 = np.zeros(1)
        ddd3 = ddd4 = np.zeros(k)
    lp = _loop(mech, theta2, w2, cp.L - d3[0], -dd3[0], -ddd3, rk.L - d4[0], -dd4[0], -ddd4)
    X, Xi = cp.x[:, None] - u3, rk.x[:, None] - u4
    om3, al3, om4, al4 = lp["omega3"], lp["alpha3"], lp["omega4"], lp["alpha4"]
    aAx, aAy = lp["aA"] @ lp["e3"], lp["aA"] @ lp["j3"]
    a3x = aAx - al3 * v - om3**2 * X - 2.0 * om3 * vd - udd3
    a3y = aAy + al3 * X - om3**2 * v - 2.0 * om3 * ud3 + vdd
    a4x = -al4 * w - om4**2 * Xi - 2.0 * om4 * wd - udd4
    a4y = al4 * Xi - om4**2 * w - 2.0 * om4 * ud4 + wdd
    Dx, Dy = -cp.m * a3x, -cp.m * a3y
    Ex, Ey = -rk.m * a4x, -rk.m * a4y
    F43 = np.array([lp["e3"] @ P, lp["j3"] @ P])  # on the coupler at B, coupler frame
    F23 = -F43 - np.array([Dx.sum(0), Dy.sum(0)])
    F34 = -np.array([lp["e4"] @ P, lp["j4"] @ P])  # on the rocker at B, rocker frame
    F14 = -F34 - np.array([Ex.sum(0), Ey.sum(0)])
    return dict(
        loop=lp, X=X, Xi=Xi, u3d=ud3, u4d=ud4, a3x=a3x, a3y=a3y, a4x=a4x, a4y=a4y,
        Dx=Dx, Dy=Dy, Ex=Ex, Ey=Ey, F43=F43, F23=F23, F34=F34, F14=F14,
        M3=_cut_moments(X, v, Dx, Dy, F23), M4=_cut_moments(Xi, w, Ex, Ey, F14),
        about_A=lp["c3"] * F43[1] + np.sum(X * Dy - v * Dx, axis=0),
        about_O4=lp["c4"] * F34[1] + np.sum(Xi * Ey - w * Ex, axis=0),
    )  # fmt: skip


def _cut_moments(X, q, Dx, Dy, F0):
    """M_i (n, k) of each link cut at each mass: the moment of the forces on the part
    between its first pin and the cut about the deflected station (2.78, sagging
    positive), at the deformed positions (X, q); F0 the force at the first pin."""
    return (
        F0[1] * X
        - F0[0] * q
        + X * np.cumsum(Dy, axis=0)
        - np.cumsum(X * Dy, axis=0)
        - q * np.cumsum(Dx, axis=0)
        + np.cumsum(q * Dx, axis=0)
    )


def _state(mech, rocker, v, vd, w, wd):
    """The links and the state as (n, 1) columns, its shapes checked."""
    links = _links(mech, rocker)
    arrays = [np.asarray(a, dtype=float) for a in (v, vd, w, wd)]
    sizes = (links[0].x.size,) * 2 + (links[1].x.size,) * 2
    for name, a, n in zip(("v", "vd", "w", "wd"), arrays, sizes):
        if a.shape != (n,):
            raise ParameterError(f"{name} has shape {a.shape}, but the link has {n} masses")
    return links, [a[:, None] for a in arrays]


def _speed(mech: FourBar, omega2) -> float:
    return mech.omega2 if omega2 is None else real("omega2", omega2, "crank speed [rad/s]")


def _residuals(mech, links, theta2, w2, state, U, foreshortening):
    """The n3 + 1 + n4 + 1 balances [N m] for k columns U of unknowns (vdd, wdd, P_X,
    P_Y): the coupler's bending equation at each mass, its moment about A, the rocker's
    at each mass, its moment about O4. Zero at the solution; affine in U."""
    n3, n4 = links[0].x.size, links[1].x.size
    v, vd, w, wd = state
    vdd, wdd, P = U[:n3], U[n3 : n3 + n4], U[n3 + n4 :]
    f = _evaluate(mech, links, theta2, w2, v, vd, w, wd, vdd, wdd, P, foreshortening)
    cp, rk = links
    return np.concatenate(
        [
            f["M3"] - cp.EI * (cp.K @ v),
            f["about_A"][None, :],
            f["M4"] - rk.EI * (rk.K @ w),
            f["about_O4"][None, :],
        ]
    )


def system(
    mech: FourBar,
    rocker: ElasticRocker,
    theta2: float,
    v,
    vd,
    w,
    wd,
    foreshortening: bool = True,
    omega2: float | None = None,
):
    """The balances as a dense affine system, A u + r0 = 0, u = (vdd, wdd, P_X, P_Y).

    P is the force on the coupler by the rocker at B (global). Rows: the coupler's
    bending equation at each mass, its moment about A, the rocker's bending equation at
    each mass, its moment about O4; all in N m (module docstring). The columns are central
    differences of the literal balances with a large step (exact for an affine map; the
    step makes the rounding of r0 negligible).

    Parameters
    ----------
    mech : FourBar
        The linkage, both links elastic (``n_masses``, ``rocker_n_masses`` >= 1),
        undamped.
    rocker : ElasticRocker
        The rocker, the FourBar's own (``rocker_of``).
    theta2 : float
        Crank angle [rad].
    v, vd : array_like, shape (n3,)
        Coupler deflections [m] and their rates [m/s].
    w, wd : array_like, shape (n4,)
        Rocker deflections [m] and their rates [m/s].
    foreshortening : bool
        The chords' shortening and the masses' axial motion taken in (True), or the
        chords kept at L3, L4 (the thesis model of ``four_bar_elastic``).
    omega2 : float or None
        Crank speed [rad/s]; None takes ``mech.omega2``, 0 holds the crank.

    Returns
    -------
    A : ndarray, shape (n3 + n4 + 2, n3 + n4 + 2)
        The matrix [N m per unit of each unknown].
    r0 : ndarray, shape (n3 + n4 + 2,)
        The balances at u = 0 [N m].

    Raises
    ------
    ParameterError
        For a rigid coupler or rocker, damping, a rocker not the FourBar's, or a state of
        the wrong shape.
    """
    links, state = _state(mech, rocker, v, vd, w, wd)
    w2 = _speed(mech, omega2)
    size = links[0].x.size + links[1].x.size + 2
    big = 1e10
    U = np.concatenate([np.zeros((size, 1)), big * np.eye(size), -big * np.eye(size)], axis=1)
    R = _residuals(mech, links, theta2, w2, state, U, foreshortening)
    return (R[:, 1 : size + 1] - R[:, size + 1 :]) / (2.0 * big), R[:, 0]


def accelerations(
    mech: FourBar,
    rocker: ElasticRocker,
    theta2: float,
    v,
    vd,
    w,
    wd,
    foreshortening: bool = True,
    omega2: float | None = None,
):
    """The deflection accelerations of both links, by a dense solve of ``system``.

    Parameters
    ----------
    mech : FourBar
        The linkage, both links elastic, undamped.
    rocker : ElasticRocker
        The rocker, the FourBar's own (``rocker_of``).
    theta2 : float
        Crank angle [rad].
    v, vd : array_like, shape (n3,)
        Coupler deflections from its chord, along j3 [m], and their rates [m/s].
    w, wd : array_like, shape (n4,)
        Rocker deflections from its chord, along j4 [m], and their rates [m/s].
    foreshortening : bool
        The foreshortening model (True) or the thesis model.
    omega2 : float or None
        Crank speed [rad/s]; None takes ``mech.omega2``, 0 holds the crank.

    Returns
    -------
    vdd : ndarray, shape (n3,)
        Coupler deflection accelerations d2v/dt2 [m/s^2] (relative to its chord frame).
    wdd : ndarray, shape (n4,)
        Rocker deflection accelerations d2w/dt2 [m/s^2].
    """
    A, r0 = system(mech, rocker, theta2, v, vd, w, wd, foreshortening, omega2)
    u = np.linalg.solve(A, -r0)
    n3 = mech.n_masses
    return u[:n3], u[n3:-2]


def _at(mech, rocker, theta2, v, vd, w, wd, vdd, wdd, foreshortening, omega2, P=None):
    """``_evaluate`` of one state with given accelerations (one column)."""
    links, state = _state(mech, rocker, v, vd, w, wd)
    vdd = np.asarray(vdd, float).reshape(-1, 1)
    wdd = np.asarray(wdd, float).reshape(-1, 1)
    if vdd.shape[0] != links[0].x.size or wdd.shape[0] != links[1].x.size:
        raise ParameterError("vdd and wdd must have the links' numbers of masses")
    P = np.zeros((2, 1)) if P is None else np.asarray(P, float).reshape(2, 1)
    f = _evaluate(mech, links, theta2, _speed(mech, omega2), *state, vdd, wdd, P, foreshortening)
    return links, state, f


def chords(
    mech: FourBar,
    rocker: ElasticRocker,
    theta2: float,
    v,
    vd,
    w,
    wd,
    vdd,
    wdd,
    foreshortening: bool = True,
    omega2: float | None = None,
) -> DeformedChords:
    """The loop closed on the deformed chords c3, c4, with its rates and accelerations.

    Parameters
    ----------
    mech : FourBar
        The linkage, both links elastic, undamped.
    rocker : ElasticRocker
        The rocker, the FourBar's own.
    theta2 : float
        Crank angle [rad].
    v, vd, vdd : array_like, shape (n3,)
        Coupler deflections [m], rates [m/s], accelerations [m/s^2] (the last enter only
        d2c3/dt2 and so alpha3, alpha4).
    w, wd, wdd : array_like, shape (n4,)
        Rocker deflections [m], rates [m/s], accelerations [m/s^2].
    foreshortening : bool
        The deformed chords (True) or the chords at L3, L4.
    omega2 : float or None
        Crank speed [rad/s]; None takes ``mech.omega2``.

    Returns
    -------
    DeformedChords
        Global positions [m], angles [rad], rates [rad/s], accelerations [rad/s^2], the
        chords [m] and their derivatives.
    """
    _, _, f = _at(mech, rocker, theta2, v, vd, w, wd, vdd, wdd, foreshortening, omega2)
    return _deformed(f["loop"], theta2, _speed(mech, omega2))


def _deformed(lp: dict, theta2: float, w2: float) -> DeformedChords:
    """``_loop``'s dict of one column as a ``DeformedChords``."""
    return DeformedChords(
        theta2=float(theta2),
        omega2=float(w2),
        A=lp["A"],
        B=lp["B"],
        O4=lp["O4"],
        theta3=lp["theta3"],
        omega3=lp["omega3"],
        alpha3=float(lp["alpha3"][0]),
        theta4=lp["theta4"],
        omega4=lp["omega4"],
        alpha4=float(lp["alpha4"][0]),
        aA=lp["aA"],
        e3=lp["e3"],
        j3=lp["j3"],
        e4=lp["e4"],
        j4=lp["j4"],
        c3=float(lp["c3"]),
        c3_rate=float(lp["c3d"]),
        c3_acceleration=float(lp["c3dd"][0]),
        c4=float(lp["c4"]),
        c4_rate=float(lp["c4d"]),
        c4_acceleration=float(lp["c4dd"][0]),
    )


def positions(
    mech: FourBar, rocker: ElasticRocker, theta2: float, v, w, foreshortening: bool = True
):
    """Global positions of the masses and of B, from the loop closure alone:
    r_i = A + X_i e3 + v_i j3, q_j = O4 + Xi_j e4 + w_j j4, B = A + c3 e3 = O4 + c4 e4.

    Parameters
    ----------
    mech : FourBar
        The linkage, both links elastic.
    rocker : ElasticRocker
        The rocker, the FourBar's own.
    theta2 : float
        Crank angle [rad].
    v, w : array_like, shape (n3,), (n4,)
        Deflections of the coupler and of the rocker [m].
    foreshortening : bool
        The deformed chords and the axial shifts u (True), or the thesis model's.

    Returns
    -------
    r3 : ndarray, shape (n3, 2)
        The coupler's masses [m].
    r4 : ndarray, shape (n4, 2)
        The rocker's masses [m].
    B : ndarray, shape (2,)
        The pin B [m].
    """
    v, w = np.asarray(v, float), np.asarray(w, float)
    z3, z4 = np.zeros_like(v), np.zeros_like(w)
    _, _, f = _at(mech, rocker, theta2, v, z3, w, z4, z3, z4, foreshortening, 0.0)
    lp = f["loop"]
    r3 = lp["A"] + np.outer(f["X"][:, 0], lp["e3"]) + np.outer(v, lp["j3"])
    r4 = lp["O4"] + np.outer(f["Xi"][:, 0], lp["e4"]) + np.outer(w, lp["j4"])
    return r3, r4, lp["B"]


def velocities(
    mech: FourBar,
    rocker: ElasticRocker,
    theta2: float,
    v,
    vd,
    w,
    wd,
    foreshortening: bool = True,
    omega2: float | None = None,
):
    """Global velocities of the masses and of B that the model's kinematics implies.

    r = A + X e3 + v j3 gives dr/dt = v_A + (dX/dt - omega3 v) e3 + (dv/dt + omega3 X) j3
    with dX/dt = -du/dt (the rocker's likewise from O4, fixed), and B = A + c3 e3 gives
    v_A + dc3/dt e3 + c3 omega3 j3.

    Parameters
    ----------
    mech : FourBar
        The linkage, both links elastic.
    rocker : ElasticRocker
        The rocker, the FourBar's own.
    theta2 : float
        Crank angle [rad].
    v, vd : array_like, shape (n3,)
        Coupler deflections [m] and rates [m/s].
    w, wd : array_like, shape (n4,)
        Rocker deflections [m] and rates [m/s].
    foreshortening : bool
        The foreshortening model (True) or the thesis model.
    omega2 : float or None
        Crank speed [rad/s]; None takes ``mech.omega2``.

    Returns
    -------
    v3 : ndarray, shape (n3, 2)
        The coupler's masses [m/s].
    v4 : ndarray, shape (n4, 2)
        The rocker's masses [m/s].
    vB : ndarray, shape (2,)
        The pin B [m/s].
    """
    z3, z4 = np.zeros(np.shape(v)), np.zeros(np.shape(w))
    _, (v_, vd_, w_, wd_), f = _at(
        mech, rocker, theta2, v, vd, w, wd, z3, z4, foreshortening, omega2
    )
    lp, w2 = f["loop"], _speed(mech, omega2)
    vA = w2 * (_PERP @ lp["A"])
    om3, om4, X, Xi = lp["omega3"], lp["omega4"], f["X"][:, 0], f["Xi"][:, 0]
    e3, j3, e4, j4 = lp["e3"], lp["j3"], lp["e4"], lp["j4"]
    v3 = vA + np.outer(-f["u3d"][:, 0] - om3 * v_[:, 0], e3) + np.outer(vd_[:, 0] + om3 * X, j3)
    v4 = np.outer(-f["u4d"][:, 0] - om4 * w_[:, 0], e4) + np.outer(wd_[:, 0] + om4 * Xi, j4)
    vB = vA + lp["c3d"] * e3 + lp["c3"] * om3 * j3
    return v3, v4, vB


def global_accelerations(
    mech: FourBar,
    rocker: ElasticRocker,
    theta2: float,
    v,
    vd,
    w,
    wd,
    vdd,
    wdd,
    foreshortening: bool = True,
    omega2: float | None = None,
):
    """Global accelerations of the masses and of B from the model's chord-frame formulas.

    The chord-frame components of the module docstring turned into the global frame; B's
    from the coupler's side, a_A + (d2c3/dt2 - c3 omega3^2) e3 + (c3 alpha3 +
    2 dc3/dt omega3) j3.

    Parameters
    ----------
    mech : FourBar
        The linkage, both links elastic.
    rocker : ElasticRocker
        The rocker, the FourBar's own.
    theta2 : float
        Crank angle [rad].
    v, vd, vdd : array_like, shape (n3,)
        Coupler deflections [m], rates [m/s], accelerations [m/s^2].
    w, wd, wdd : array_like, shape (n4,)
        Rocker deflections [m], rates [m/s], accelerations [m/s^2].
    foreshortening : bool
        The foreshortening model (True) or the thesis model.
    omega2 : float or None
        Crank speed [rad/s]; None takes ``mech.omega2``.

    Returns
    -------
    a3 : ndarray, shape (n3, 2)
        The coupler's masses [m/s^2].
    a4 : ndarray, shape (n4, 2)
        The rocker's masses [m/s^2].
    aB : ndarray, shape (2,)
        The pin B [m/s^2].
    """
    _, _, f = _at(mech, rocker, theta2, v, vd, w, wd, vdd, wdd, foreshortening, omega2)
    lp = f["loop"]
    e3, j3, e4, j4 = lp["e3"], lp["j3"], lp["e4"], lp["j4"]
    a3 = np.outer(f["a3x"][:, 0], e3) + np.outer(f["a3y"][:, 0], j3)
    a4 = np.outer(f["a4x"][:, 0], e4) + np.outer(f["a4y"][:, 0], j4)
    c3, c3d, c3dd, om3, al3 = lp["c3"], lp["c3d"], lp["c3dd"][0], lp["omega3"], lp["alpha3"][0]
    aB = lp["aA"] + (c3dd - c3 * om3**2) * e3 + (c3 * al3 + 2.0 * c3d * om3) * j3
    return a3, a4, aB


def joint_forces(
    mech: FourBar,
    rocker: ElasticRocker,
    theta2: float,
    v,
    vd,
    w,
    wd,
    vdd,
    wdd,
    foreshortening: bool = True,
    omega2: float | None = None,
) -> JointForces:
    """The joint forces for given deflections, rates and accelerations of both links.

    The pin force at B from the two links' moment balances about A and O4 (deformed
    arms: P . j3 = -(1/c3) sum (X_i D_yi - v_i D_xi), P . j4 = (1/c4) sum (Xi_j E_yj -
    w_j E_xj)), then each link's force balance for the force at its first pin, and the
    massless crank's (``four_bar_elastic.with_crank``) for O2 and the torque.

    Parameters
    ----------
    mech : FourBar
        The linkage, both links elastic, undamped.
    rocker : ElasticRocker
        The rocker, the FourBar's own.
    theta2 : float
        Crank angle [rad].
    v, vd, vdd : array_like, shape (n3,)
        Coupler deflections [m], rates [m/s], accelerations [m/s^2].
    w, wd, wdd : array_like, shape (n4,)
        Rocker deflections [m], rates [m/s], accelerations [m/s^2].
    foreshortening : bool
        The foreshortening model (True) or the thesis model.
    omega2 : float or None
        Crank speed [rad/s]; None takes ``mech.omega2``.

    Returns
    -------
    JointForces
        ``F23``, ``F43`` on the coupler (by the crank at A, by the rocker at B) in the
        deformed coupler chord's frame (x along A -> B); ``F34`` (= -F43), ``F14`` on the
        rocker (by the coupler at B, by the ground at O4) in the deformed rocker chord's
        frame (x along O4 -> B); ``F12`` the ground's force on the crank (global) and
        ``torque`` the driving torque on the crank (counter-clockwise positive) [N],
        [N m]; ``theta3``, ``theta4`` the deformed chords' angles [rad].
    """
    (cp, rk), (v_, _, w_, _), f = _at(
        mech, rocker, theta2, v, vd, w, wd, vdd, wdd, foreshortening, omega2
    )
    lp = f["loop"]
    s3 = -np.sum(f["X"] * f["Dy"] - v_ * f["Dx"]) / lp["c3"]
    s4 = np.sum(f["Xi"] * f["Ey"] - w_ * f["Ex"]) / lp["c4"]
    P = np.linalg.solve(np.array([lp["j3"], lp["j4"]]), np.array([s3, s4]))
    _, _, f = _at(mech, rocker, theta2, v, vd, w, wd, vdd, wdd, foreshortening, omega2, P)
    loop = _deformed(f["loop"], theta2, _speed(mech, omega2)).as_chords()
    return with_crank(loop, {k: f[k][:, 0] for k in ("F23", "F43", "F34", "F14")})


def first_order_rhs(
    mech: FourBar,
    rocker: ElasticRocker,
    foreshortening: bool = True,
    omega2: float | None = None,
    theta2_start: float = 0.0,
):
    """f(t, y) for y = (v, w, vd, wd), for scipy.integrate.solve_ivp.

    Parameters
    ----------
    mech : FourBar
        The linkage, both links elastic, undamped.
    rocker : ElasticRocker
        The rocker, the FourBar's own.
    foreshortening : bool
        The foreshortening model (True) or the thesis model.
    omega2 : float or None
        Crank speed [rad/s]; None takes ``mech.omega2``, 0 holds the crank at
        ``theta2_start``.
    theta2_start : float
        Crank angle at t = 0 [rad]; theta2 = theta2_start + omega2 t.

    Returns
    -------
    callable
        ``f(t, y)``: t [s], y = (v [m], w [m], vd [m/s], wd [m/s]) of shape
        (2 (n3 + n4),); returns (vd, wd, vdd, wdd).
    """
    cp, rk = _links(mech, rocker)
    n3, n4 = cp.x.size, rk.x.size
    w2 = _speed(mech, omega2)

    def f(t, y):
        """dy/dt = (vd, wd, vdd, wdd) at time t [s], by ``accelerations``."""
        v, w = y[:n3], y[n3 : n3 + n4]
        vd, wd = y[n3 + n4 : 2 * n3 + n4], y[2 * n3 + n4 :]
        vdd, wdd = accelerations(
            mech, rocker, theta2_start + w2 * t, v, vd, w, wd, foreshortening, w2
        )
        return np.concatenate([vd, wd, vdd, wdd])

    return f
