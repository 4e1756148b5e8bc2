"""Dense reference of the four-bar whose coupler is RIGID and whose rocker is an elastic
lumped beam.

The rocker is the one of ``four_bar_elastic`` and ``docs/elastic_rocker.md`` without a
change: the thesis's lumped beam (Çömen 2011, Chapter 2) on its chord O4 -> B, n4 equal
masses m4 = rho4 A4 L4/n4 at xi_j = (2j - 1) L4/(2 n4) (2.65-2.67), deflected by w_j along
the rocker frame's j axis (R4), pinned at both ends, its masses accelerating as (R6).
Frames and signs are those of ``docs/conventions.md``: the coupler frame has its origin
at A, x from A towards B, y turned +90 degrees; the rocker frame its origin at O4, x from
O4 towards B. The chords keep their lengths, so the loop O2 A B O4 moves as the rigid
four-bar does ((R1)-(R3), ``four_bar_elastic.chords``).

The coupler AB is a rigid bar of mass M3 = rho A L3 (``mech.M3``, the coupler's section
and material; the coupler's ``n_masses`` is not used), its centre of mass G at the middle
of AB and its moment of inertia about G, I_G, given (``coupler_inertia``; None: the
uniform bar's M3 L3^2/12). Its acceleration follows from the chord's, with
a_A = -L2 omega2^2 e2 (coupler-frame components):

    a_Gx = a_A . i3 - omega3^2 L3/2,    a_Gy = a_A . j3 + alpha3 L3/2              (C1)

and its D'Alembert force and couple are D3 = -M3 a_G at G and C3 = -I_G alpha3. No
gravity, no damping. Call P the force on the coupler by the rocker at B; the rocker gets
-P (R7). The coupler's force balance gives the force at A on it by the crank,

    F23 = -F43 - D3,    F43 = (P . i3, P . j3)                                       (C2)

and its moment balance about A (the arms L3 i3 of B and L3/2 i3 of G),

    L3 F43_y + (L3/2) D3_y + C3 = 0,   i.e.  P . j3 = s3 = (I_G alpha3 + M3 (L3/2) a_Gy)/L3
                                                                                     (C3)

which involves no deflection: the rigid coupler alone sets the transverse component of P
along its own frame. The rocker's moment balance about O4 (R9) sets P . j4 = s4 =
(1/L4) sum_j (xi_j E_yj - w_j E_xj) (R11), and the rocker's bending equation at each
station, E4 I4 (K4 w)_j = M_j (R12), (R14), closes the system, M_j the moment of the
forces on the part between O4 and the cut, with F14 = -F34 - sum_j E_j (R8) and
F34 = (-P . i4, -P . j4). The rocker's D'Alembert forces E_j = -m4 b_j keep every
nonlinear term of (R6) (alpha4 w, omega4^2 w, the Coriolis 2 omega4 wd).

Per evaluation the unknowns are u = (wdd_1 .. wdd_n4, P_X, P_Y) (global components of P;
F23 is eliminated by (C2)); the n4 + 2 balances (R14) at each station, (R9) of the rocker
about O4 and (C3) of the coupler about A, all in N m, are affine in u. The matrix is taken
column by column (central differences of the literal balances with a large step, exact
for an affine map, as ``four_bar_elastic`` does) and solved densely with numpy
(O(n4^3)). Joint forces follow: P from (C3) and (R11), F23 from (C2), F14 from (R8), and
for the massless rigid crank F12 = F23 and the driving torque T = (r_A x F23)_z (R10).

Linearised variant (``linear=True``), exactly as ``four_bar_elastic`` defines its own for
the rocker: every force that multiplies a deflection takes its rigid-body value, the
value at w = wd = wdd = 0 (the rigid coupler and the rocker as a rigid lumped bar of
inertia sum m4 xi_j^2 about O4). Here these are the rocker's axial D'Alembert forces E_x
in the w E_x terms of its moment about O4 (R9), (R11) and of its cut moments (R12), and
the axial force at its first pin, F14_x, in the F14_x w_j term of (R12); with
F14 = -F34 - sum E this is the rigid-body axial force at B, phi = F34 . i4, less the
rigid sum of E_x. The coupler, rigid, has no deflection to multiply. Everything else (the
transverse forces, F14_y, the E_y with wdd) keeps its full value, as in
``four_bar_elastic``.

It imports nothing of the kernels (``flexmech.core``) nor of ``flexmech.solve``; from
``four_bar_elastic`` it takes the chords, the rocker's data, its lumped stations, its
D'Alembert forces and its cut moments, and from ``reference`` the difference matrix 2.82.
Slow by design.
"""

from __future__ import annotations

from dataclasses import replace
from typing import NamedTuple

import numpy as np

from ..errors import ParameterError
from ..model.checks import non_negative
from ..model.four_bar import FourBar
from .four_bar_elastic import (
    Chords,
    ElasticRocker,
    JointForces,
    _cut_moments,
    _dalembert,
    _Link,
    chords,
    stations,
    with_crank,
)
from .reference import difference_matrix

#: The elastic rocker's fields and the ``FourBar`` fields that give them when left None.
_FOUR_BAR_ROCKER = {"E": "rocker_E", "rho": "rocker_rho", "b": "rocker_b", "h": "rocker_h"}


class _Coupler(NamedTuple):
    """The rigid coupler's data."""

    L: float  # length L3 [m]
    M: float  # mass M3 [kg]
    IG: float  # moment of inertia about its centre G [kg m^2]


def resolve_rocker(mech: FourBar, rocker: ElasticRocker) -> ElasticRocker:
    """The rocker with every field set, the coupler's ``n_masses`` never used.

    A field left None takes the four-bar's own elastic-rocker field where that is set
    (``rocker_n_masses`` >= 1, ``rocker_E``, ``rocker_rho``, ``rocker_b``, ``rocker_h``),
    else, through ``ElasticRocker.resolve``, the coupler's section and material. The
    number of masses never falls back on the coupler's ``n_masses``, which describes an
    elastic coupler and means nothing here.

    Parameters
    ----------
    mech : FourBar
        The linkage.
    rocker : ElasticRocker
        The rocker as given.

    Returns
    -------
    ElasticRocker
        A rocker with every field set.

    Raises
    ------
    ParameterError
        If neither the rocker nor the four-bar gives the rocker's number of masses.
    """
    given = {}
    if rocker.n_masses is None:
        n4 = getattr(mech, "rocker_n_masses", 0)
        if not n4:
            raise ParameterError(
                "the rocker's n_masses is not set: give ElasticRocker(n_masses=...) or "
                "FourBar(rocker_n_masses=...) (the coupler's n_masses is not used: it is rigid)"
            )
        given["n_masses"] = n4
    for name, field in _FOUR_BAR_ROCKER.items():
        if getattr(rocker, name) is None and getattr(mech, field, None) is not None:
            given[name] = getattr(mech, field)
    return replace(rocker, **given).resolve(mech)


def _parts(mech: FourBar, rocker: ElasticRocker, coupler_inertia) -> tuple[_Coupler, _Link]:
    """The rigid coupler's and the elastic rocker's data."""
    if mech.rayleigh_alpha != 0.0 or mech.rayleigh_beta != 0.0:
        raise ParameterError(
            "the rigid-coupler reference has no damping: give rayleigh_alpha = rayleigh_beta = 0"
        )
    L3, L4 = mech.L3, mech.lengths[3]
    M3 = mech.M3
    if coupler_inertia is None:
        IG = M3 * L3**2 / 12.0
    else:
        IG = non_negative(
            "coupler_inertia", coupler_inertia, "the coupler's moment of inertia about G [kg m^2]"
        )
    n4 = rocker.n_masses
    rock = _Link(
        L4,
        rocker.mass_per_length * L4 / n4,
        rocker.EI,
        stations(n4, L4),
        difference_matrix(n4, L4),
    )
    return _Coupler(L3, M3, IG), rock


def _forces(c: Chords, cp: _Coupler, rk: _Link, w, wd, wdd, P) -> dict:
    """The D'Alembert forces and the joint forces for a given pin force P at B (global).

    Returns a dict: ``D3`` (the coupler's D'Alembert force at G, coupler frame), ``C3``
    (its D'Alembert couple [N m]), ``Ex``, ``Ey`` (the rocker's, per mass, rocker frame),
    and the joint forces ``F43``, ``F23`` (coupler frame), ``F34``, ``F14`` (rocker
    frame), each an array (x, y): (C1), (C2), (R6)-(R8)."""
    aGx = c.aA @ c.e3 - c.omega3**2 * cp.L / 2.0  # (C1)
    aGy = c.aA @ c.j3 + c.alpha3 * cp.L / 2.0
    D3 = -cp.M * np.array([aGx, aGy])
    C3 = -cp.IG * c.alpha3
    Ex, Ey = _dalembert(rk.m, rk.x, w, wd, wdd, 0.0, 0.0, c.omega4, c.alpha4)  # (R6)
    F43 = np.array([P @ c.e3, P @ c.j3])  # (R7)
    F23 = -F43 - D3  # (C2)
    F34 = np.array([-P @ c.e4, -P @ c.j4])  # (R7), Newton's third law at B
    F14 = -F34 - np.array([Ex.sum(), Ey.sum()])  # (R8)
    return {"D3": D3, "C3": C3, "Ex": Ex, "Ey": Ey, "F43": F43, "F23": F23, "F34": F34, "F14": F14}


def _pin_force(c: Chords, cp: _Coupler, rk: _Link, f: dict, w) -> np.ndarray:
    """P (global) from the coupler's moment about A (C3), P . j3 = s3, and the rocker's
    about O4 (R11), P . j4 = s4 = (1/L4) sum (xi Ey - w Ex), given the D'Alembert forces
    in ``f`` (its ``Ex`` the full or the rigid-body axial forces)."""
    s3 = -(0.5 * cp.L * f["D3"][1] + f["C3"]) / cp.L
    s4 = (rk.x @ f["Ey"] - w @ f["Ex"]) / rk.L
    return np.linalg.solve(np.array([c.j3, c.j4]), np.array([s3, s4]))


def _rigid_forces(c: Chords, cp: _Coupler, rk: _Link) -> dict:
    """The forces of the rigid linkage (w = wd = wdd = 0): the values the linearised
    variant gives every force that multiplies a deflection."""
    zero = np.zeros(rk.x.size)
    f0 = _forces(c, cp, rk, zero, zero, zero, np.zeros(2))
    P0 = _pin_force(c, cp, rk, f0, zero)
    return _forces(c, cp, rk, zero, zero, zero, P0)


def _residuals(c: Chords, cp: _Coupler, rk: _Link, w, wd, u, rigid) -> np.ndarray:
    """The n4 + 2 balances [N m] for u = (wdd, P_X, P_Y): the rocker's bending equation
    at each station (R14), its moment about O4 (R9), the coupler's moment about A (C3).
    Zero at the solution; affine in u. ``rigid``: the rigid-body forces
    (``_rigid_forces``) in the linearised variant, None for all terms."""
    n4 = rk.x.size
    wdd, P = u[:n4], u[n4:]
    f = _forces(c, cp, rk, w, wd, wdd, P)
    r = f if rigid is None else rigid
    M4 = _cut_moments(rk.x, w, f["Ey"], f["F14"], r["Ex"], r["F14"][0])  # (R12)
    about_O4 = rk.L * f["F34"][1] + rk.x @ f["Ey"] - w @ r["Ex"]  # (R9)
    about_A = cp.L * f["F43"][1] + 0.5 * cp.L * f["D3"][1] + f["C3"]  # (C3)
    return np.concatenate([M4 - rk.EI * (rk.K @ w), [about_O4, about_A]])


def _state(mech, rocker, w, wd, coupler_inertia):
    """The rocker resolved, the parts, and the state as float arrays of the right size."""
    rocker = resolve_rocker(mech, rocker)
    cp, rk = _parts(mech, rocker, coupler_inertia)
    arrays = [np.asarray(a, dtype=float) for a in (w, wd)]
    for name, a in zip(("w", "wd"), arrays):
        if a.shape != (rk.x.size,):
            raise ParameterError(
                f"{name} has shape {a.shape}, but the rocker has {rk.x.size} masses"
            )
    return rocker, cp, rk, arrays


def _matrix(c, cp, rk, w, wd, rigid):
    """``system``'s A and r0 for given chords and parts."""
    size = rk.x.size + 2
    zero = np.zeros(size)
    r0 = _residuals(c, cp, rk, w, wd, zero, rigid)
    big = 1e10
    A = np.empty((size, size))
    for k in range(size):
        e = zero.copy()
        e[k] = big
        A[:, k] = (
            _residuals(c, cp, rk, w, wd, e, rigid) - _residuals(c, cp, rk, w, wd, -e, rigid)
        ) / (2.0 * big)
    return A, r0


def system(
    mech: FourBar,
    rocker: ElasticRocker,
    theta2: float,
    w,
    wd,
    linear: bool = False,
    omega2: float | None = None,
    coupler_inertia: float | None = None,
):
    """The balances as a dense affine system, A u + r0 = 0, u = (wdd, P_X, P_Y).

    Rows: the rocker's bending equation at each station (R14), its moment about O4 (R9),
    the rigid coupler's moment about A (C3); all in N m. The columns are central
    differences of the literal balances with a large step (exact for an affine map; the
    step makes the rounding of r0 negligible).

    Parameters
    ----------
    mech : FourBar
        The linkage (lengths, branch, speed; the coupler's section and material give its
        mass M3). Undamped.
    rocker : ElasticRocker
        The rocker (``resolve_rocker`` fills its fields left None).
    theta2 : float
        Crank angle [rad].
    w, wd : array_like, shape (n4,)
        Rocker deflections [m] and their rates [m/s].
    linear : bool
        The linearised variant if True.
    omega2 : float or None
        Crank speed [rad/s]; None takes ``mech.omega2``, 0 holds the crank.
    coupler_inertia : float or None
        The coupler's moment of inertia about its centre G [kg m^2], >= 0; None: the
        uniform bar's M3 L3^2/12.

    Returns
    -------
    A : ndarray, shape (n4 + 2, n4 + 2)
        The matrix [N m per unit of each unknown].
    r0 : ndarray, shape (n4 + 2,)
        The balances at u = 0 [N m].
    """
    rocker, cp, rk, (w, wd) = _state(mech, rocker, w, wd, coupler_inertia)
    c = chords(mech, theta2, omega2)
    rigid = _rigid_forces(c, cp, rk) if linear else None
    return _matrix(c, cp, rk, w, wd, rigid)


def accelerations(
    mech: FourBar,
    rocker: ElasticRocker,
    theta2: float,
    w,
    wd,
    linear: bool = False,
    omega2: float | None = None,
    coupler_inertia: float | None = None,
) -> np.ndarray:
    """The rocker's deflection accelerations, by a dense solve of ``system``.

    Parameters
    ----------
    mech : FourBar
        The linkage (lengths, branch, speed; the coupler's section and material give its
        mass M3). Undamped.
    rocker : ElasticRocker
        The rocker (``resolve_rocker`` fills its fields left None).
    theta2 : float
        Crank angle [rad].
    w, wd : array_like, shape (n4,)
        Rocker deflections [m] and their rates [m/s].
    linear : bool
        The linearised variant (forces that multiply a deflection at their rigid-body
        value) if True.
    omega2 : float or None
        Crank speed [rad/s]; None takes ``mech.omega2``, 0 holds the crank.
    coupler_inertia : float or None
        The coupler's moment of inertia about its centre G [kg m^2], >= 0; None: the
        uniform bar's M3 L3^2/12.

    Returns
    -------
    ndarray, shape (n4,)
        wdd, the rocker's deflection accelerations [m/s^2].
    """
    A, r0 = system(mech, rocker, theta2, w, wd, linear, omega2, coupler_inertia)
    return np.linalg.solve(A, -r0)[:-2]


def joint_forces(
    mech: FourBar,
    rocker: ElasticRocker,
    theta2: float,
    w,
    wd,
    wdd,
    linear: bool = False,
    omega2: float | None = None,
    coupler_inertia: float | None = None,
) -> JointForces:
    """The joint forces for given rocker deflections, rates and accelerations.

    The pin force at B from the coupler's moment balance about A (C3) and the rocker's
    about O4 (R11); the force at A from the coupler's force balance (C2), at O4 from the
    rocker's (R8), at O2 and the driving torque from the massless crank's (R10).

    Parameters
    ----------
    mech : FourBar
        The linkage (lengths, branch, speed; the coupler's section and material give its
        mass M3). Undamped.
    rocker : ElasticRocker
        The rocker (``resolve_rocker`` fills its fields left None).
    theta2 : float
        Crank angle [rad].
    w, wd, wdd : array_like, shape (n4,)
        Rocker deflections [m], rates [m/s], accelerations [m/s^2].
    linear : bool
        The linearised variant if True (the deflections times the rigid-body axial
        D'Alembert forces in (R11)).
    omega2 : float or None
        Crank speed [rad/s]; None takes ``mech.omega2``.
    coupler_inertia : float or None
        The coupler's moment of inertia about its centre G [kg m^2], >= 0; None: the
        uniform bar's M3 L3^2/12.

    Returns
    -------
    JointForces
        F23, F43 on the coupler (coupler frame), F34, F14 on the rocker (rocker frame),
        F12 on the crank by the ground (global), the driving torque (counter-clockwise
        positive), theta3, theta4.
    """
    rocker, cp, rk, (w, wd) = _state(mech, rocker, w, wd, coupler_inertia)
    wdd = np.asarray(wdd, float)
    if wdd.shape != (rk.x.size,):
        raise ParameterError(f"wdd has shape {wdd.shape}, but the rocker has {rk.x.size} masses")
    c = chords(mech, theta2, omega2)
    f = _forces(c, cp, rk, w, wd, wdd, np.zeros(2))
    r = _rigid_forces(c, cp, rk) if linear else f
    P = _pin_force(c, cp, rk, {**f, "Ex": r["Ex"]}, w)
    return with_crank(c, _forces(c, cp, rk, w, wd, wdd, P))


def first_order_rhs(
    mech: FourBar,
    rocker: ElasticRocker,
    nonlinear: bool = True,
    omega2: float | None = None,
    theta2_start: float = 0.0,
    coupler_inertia: float | None = None,
):
    """f(t, y) for y = (w, wd), for scipy.integrate.solve_ivp.

    Parameters
    ----------
    mech : FourBar
        The linkage (undamped).
    rocker : ElasticRocker
        The rocker.
    nonlinear : bool
        All terms, or the linearised variant.
    omega2 : float or None
        Crank speed [rad/s]; None takes ``mech.omega2``, 0 holds the crank at
        ``theta2_start``.
    theta2_start : float
        Crank angle at t = 0 [rad]; theta2 = theta2_start + omega2 t.
    coupler_inertia : float or None
        The coupler's moment of inertia about G [kg m^2]; None: M3 L3^2/12.

    Returns
    -------
    callable
        ``f(t, y)``: t [s], y = (w [m], wd [m/s]) of shape (2 n4,); returns (wd, wdd).
    """
    rocker = resolve_rocker(mech, rocker)
    n4 = rocker.n_masses
    w2 = mech.omega2 if omega2 is None else float(omega2)

    def f(t, y):
        """dy/dt = (wd, wdd) at time t [s], by ``accelerations``."""
        w, wd = y[:n4], y[n4:]
        wdd = accelerations(
            mech, rocker, theta2_start + w2 * t, w, wd, not nonlinear, w2, coupler_inertia
        )
        return np.concatenate([wd, wdd])

    return f


def rest_matrices(mech: FourBar, rocker: ElasticRocker, coupler_inertia: float | None = None):
    """Mass and stiffness matrices of the linearised rocker, the crank held at rest.

    With the crank held (omega2 = 0, here at theta2 = 0) A and B stand still, every rigid
    rate and acceleration vanishes, and so does every rigid-body force: the linearised
    balances are linear in w, wdd = J w, and the rocker is a pinned-pinned lumped beam
    (the rigid coupler only fixes B; it takes no transverse force there, (C3), and its
    inertia does not enter). Where the crank is held does not matter. The mass matrix is
    diag(m4, ..., m4), the stiffness matrix -mass J, J taken column by column from the
    dense solve (exact: the map is linear, and the system's matrix does not depend on w).
    Its eigenvalues against the mass matrix are the squared natural frequencies (R16).

    Parameters
    ----------
    mech : FourBar
        The linkage.
    rocker : ElasticRocker
        The rocker.
    coupler_inertia : float or None
        The coupler's moment of inertia about G [kg m^2]; None: M3 L3^2/12.

    Returns
    -------
    mass : ndarray, shape (n4, n4)
        [kg].
    stiffness : ndarray, shape (n4, n4)
        [N/m].
    """
    rocker = resolve_rocker(mech, rocker)
    cp, rk = _parts(mech, rocker, coupler_inertia)
    n4 = rk.x.size
    c = chords(mech, 0.0, omega2=0.0)
    rigid = _rigid_forces(c, cp, rk)
    zero = np.zeros(n4)
    A, _ = _matrix(c, cp, rk, zero, zero, rigid)
    J = np.empty((n4, n4))
    for k in range(n4):
        w = np.zeros(n4)
        w[k] = 1.0
        r0 = _residuals(c, cp, rk, w, zero, np.zeros(n4 + 2), rigid)
        J[:, k] = np.linalg.solve(A, -r0)[:n4]
    mass = np.diag(np.full(n4, rk.m))
    return mass, -mass @ J
