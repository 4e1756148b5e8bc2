"""Dense reference of the four-bar whose coupler AND rocker are elastic lumped beams.

The derivation, with its equation numbers (R1)-(R16), is ``docs/elastic_rocker.md``;
frames and signs are those of ``docs/conventions.md``. Each elastic link is the thesis's
lumped beam (Çömen 2011, Chapter 2) on its own chord: the coupler A -> B with n3 masses,
deflections v along its chord frame's j axis, and the rocker O4 -> B with n4 masses,
deflections w along its own chord frame's j axis, both pinned at both ends. The chords
keep their lengths, so the rigid linkage (the chords) moves as the rigid four-bar does;
it is solved here on its own (circle intersection, closed-form rates). The links meet at
the pin B, where the force P on the coupler by the rocker (and -P on the rocker) couples
them.

Per evaluation the unknowns are the n3 + n4 deflection accelerations and the two
components of P. The balances are written out literally, link by link: the moment of
each link about its first pin (A, O4), and the bending equation EI (K d)_i = M_i of each
link cut at each station, M_i the moment of the forces on the part between the first pin
and the cut (2.78, for either link). They are affine in the unknowns; the matrix is
taken column by column and the system solved densely (O((n3 + n4)^3)). The linearised
variant replaces every force that multiplies a deflection by its rigid-body value (the
state v = w = 0 with zero deflection rates and accelerations), as ``reference`` does.

The crank is rigid and massless (its inertia does not enter the links' equations; it
would only add to the ground reaction at O2 and to the driving torque). No damping.

It imports nothing of the kernels; from ``reference`` it takes only the difference
matrix 2.82. Slow by design.
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import NamedTuple

import numpy as np

from ..errors import ParameterError
from ..model.checks import positive, positive_int, real
from ..model.four_bar import BRANCHES, FourBar
from .reference import difference_matrix

#: The meaning and unit of each field of ``ElasticRocker``.
ROCKER_FIELDS = {
    "n_masses": "number of lumped masses of the rocker n4 [1]",
    "E": "Young's modulus of the rocker E4 [Pa]",
    "rho": "density of the rocker rho4 [kg/m^3]",
    "b": "section width of the rocker b4 [m]",
    "h": "section height of the rocker h4, in the plane of bending [m]",
}

#: Turns a vector +90 degrees.
_PERP = np.array([[0.0, -1.0], [1.0, 0.0]])


@dataclass(frozen=True)
class ElasticRocker:
    """The rocker O4 B as a lumped, pin-ended Euler-Bernoulli beam.

    Its length is the four-bar's, L4 = ``mech.lengths[3]``. A field left None takes the
    coupler's value (``resolve``): by default the rocker has the coupler's material,
    section and number of masses. The four-bar's ``mass_ratio`` and
    ``rocker_inertia_ratio`` describe a rigid rocker and are not used: the elastic
    rocker's mass is rho4 b4 h4 L4, shared by its n4 equal masses.

    Parameters
    ----------
    n_masses : int or None
        Number of equal lumped masses n4 [1], >= 1.
    E : float or None
        Young's modulus E4 [Pa], > 0.
    rho : float or None
        Density rho4 [kg/m^3], > 0.
    b : float or None
        Section width b4 [m], > 0.
    h : float or None
        Section height h4, in the plane of the linkage [m], > 0.

    Raises
    ------
    ParameterError
        If a given field is outside its range.
    """

    n_masses: int | None = None
    E: float | None = None
    rho: float | None = None
    b: float | None = None
    h: float | None = None

    def __post_init__(self):
        for f in fields(self):
            value = getattr(self, f.name)
            if value is None:
                continue
            check = positive_int if f.name == "n_masses" else positive
            object.__setattr__(self, f.name, check(f.name, value, ROCKER_FIELDS[f.name]))

    def resolve(self, mech: FourBar) -> ElasticRocker:
        """This rocker with every field left None set to the coupler's value.

        Parameters
        ----------
        mech : FourBar
            The linkage, whose coupler gives the missing fields.

        Returns
        -------
        ElasticRocker
            A rocker with every field set.
        """
        given = {f.name: getattr(self, f.name) for f in fields(self)}
        return ElasticRocker(
            **{k: (getattr(mech, k) if val is None else val) for k, val in given.items()}
        )

    def _field(self, name: str) -> float:
        value = getattr(self, name)
        if value is None:
            raise ParameterError(
                f"the rocker's {name} is not set: call resolve(mech) to take the coupler's"
            )
        return value

    @property
    def A(self) -> float:
        """Section area b4 h4 [m^2]."""
        return self._field("b") * self._field("h")

    @property
    def I(self) -> float:  # noqa: E743 - the symbol of beam theory
        """Second moment of area b4 h4^3/12 [m^4]."""
        return self._field("b") * self._field("h") ** 3 / 12.0

    @property
    def EI(self) -> float:
        """Bending stiffness E4 I4 [N m^2]."""
        return self._field("E") * self.I

    @property
    def mass_per_length(self) -> float:
        """rho4 A4 [kg/m]."""
        return self._field("rho") * self.A


class Chords(NamedTuple):
    """The rigid linkage of the chords at one crank angle (global frame, SI units).

    ``e3``, ``j3`` are the coupler frame's axes (i from A to B, j turned +90 degrees),
    ``e4``, ``j4`` the rocker frame's (i from O4 to B). ``aA`` is the crank pin's
    acceleration; O4 is fixed, so the rocker frame's origin does not accelerate.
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


def chords(mech: FourBar, theta2: float, omega2: float | None = None) -> Chords:
    """The chords' positions, rates and accelerations at theta2 ((R1)-(R3)).

    B is where the circles about A (radius L3) and O4 (L4) meet, on the branch's side of
    the line A -> O4; the rates and accelerations are the loop's first and second time
    derivatives projected on the chords' directions, with alpha2 = 0.

    Parameters
    ----------
    mech : FourBar
        The linkage (lengths and branch).
    theta2 : float
        Crank angle [rad].
    omega2 : float or None
        Crank speed [rad/s]; None takes ``mech.omega2``. 0 holds the crank still (the
        four-bar's own field must be > 0).

    Returns
    -------
    Chords
        The rigid linkage at theta2.
    """
    L1, L2, L3, L4 = mech.lengths
    w2 = mech.omega2 if omega2 is None else real("omega2", omega2, "crank speed [rad/s]")
    e2 = np.array([np.cos(theta2), np.sin(theta2)])
    A = L2 * e2
    O4 = np.array([L1, 0.0])
    D = O4 - A
    d = float(np.hypot(D[0], D[1]))
    gamma = np.arccos((L3**2 + d**2 - L4**2) / (2.0 * L3 * d))  # angle of A B O4 at A
    th3 = float(np.arctan2(D[1], D[0]) + BRANCHES[mech.branch] * gamma)
    e3 = np.array([np.cos(th3), np.sin(th3)])
    B = A + L3 * e3
    th4 = float(np.arctan2(B[1] - O4[1], B[0] - O4[0]))
    e4 = np.array([np.cos(th4), np.sin(th4)])
    # (R2): L2 w2 j2 + L3 om3 j3 = L4 om4 j4, dotted with e4 and with e3.
    om3 = -L2 * w2 * np.sin(th4 - theta2) / (L3 * np.sin(th4 - th3))
    om4 = L2 * w2 * np.sin(th3 - theta2) / (L4 * np.sin(th3 - th4))
    # (R3): -L2 w2^2 e2 + L3 (al3 j3 - om3^2 e3) = L4 (al4 j4 - om4^2 e4), dotted likewise.
    al3 = (L2 * w2**2 * np.cos(theta2 - th4) + L3 * om3**2 * np.cos(th3 - th4) - L4 * om4**2) / (
        L3 * np.sin(th4 - th3)
    )
    al4 = (-L2 * w2**2 * np.cos(theta2 - th3) - L3 * om3**2 + L4 * om4**2 * np.cos(th4 - th3)) / (
        L4 * np.sin(th3 - th4)
    )
    return Chords(
        theta2=float(theta2),
        omega2=float(w2),
        A=A,
        B=B,
        O4=O4,
        theta3=th3,
        omega3=float(om3),
        alpha3=float(al3),
        theta4=th4,
        omega4=float(om4),
        alpha4=float(al4),
        aA=-L2 * w2**2 * e2,
        e3=e3,
        j3=_PERP @ e3,
        e4=e4,
        j4=_PERP @ e4,
    )


def stations(n: int, L: float) -> np.ndarray:
    """The masses' places along a chord, x_i = (2i - 1) L/(2n), i = 1..n (2.65-2.67) [m].

    Parameters
    ----------
    n : int
        Number of masses.
    L : float
        Chord length [m].

    Returns
    -------
    ndarray, shape (n,)
        x_i [m] from the link's first pin (A for the coupler, O4 for the rocker).
    """
    return (2.0 * np.arange(1, n + 1) - 1.0) * L / (2 * n)


def tributary_lengths(n: int, L: float) -> np.ndarray:
    """The half-sums of the node spacings at each mass, (h_i + h_{i+1})/2 [m].

    The nodes are 0, x_1..x_n, L (2.82); the spacings are l, 2l, ..., 2l, l with
    l = L/(2n), so W = 1.5 l at the end masses and 2 l inside (L for n = 1). They weight
    the bending energy (R15).

    Parameters
    ----------
    n : int
        Number of masses.
    L : float
        Chord length [m].

    Returns
    -------
    ndarray, shape (n,)
        W_i [m].
    """
    nodes = np.concatenate([[0.0], stations(n, L), [L]])
    h = np.diff(nodes)
    return 0.5 * (h[:-1] + h[1:])


def positions(mech: FourBar, rocker: ElasticRocker, theta2: float, v, w):
    """Global positions of the masses, (R4): r_i = A + x_i e3 + v_i j3, q_j = O4 + xi_j e4 +
    w_j j4.

    Parameters
    ----------
    mech : FourBar
        The linkage and its coupler.
    rocker : ElasticRocker
        The rocker (``n_masses`` may be None: the coupler's).
    theta2 : float
        Crank angle [rad].
    v, w : array_like, shape (n3,), (n4,)
        Deflections of the coupler and of the rocker [m].

    Returns
    -------
    r3 : ndarray, shape (n3, 2)
        The coupler's masses [m].
    r4 : ndarray, shape (n4, 2)
        The rocker's masses [m].
    """
    rocker = rocker.resolve(mech)
    c = chords(mech, theta2, omega2=0.0)
    v, w = np.asarray(v, float), np.asarray(w, float)
    x = stations(mech.n_masses, mech.L3)
    xi = stations(rocker.n_masses, mech.lengths[3])
    r3 = c.A + np.outer(x, c.e3) + np.outer(v, c.j3)
    r4 = c.O4 + np.outer(xi, c.e4) + np.outer(w, c.j4)
    return r3, r4


def _dalembert(m, x, d, dd, ddd, a0x, a0y, om, al):
    """D'Alembert forces (D_x, D_y) [N] of masses m at x in a chord frame whose origin
    accelerates by (a0x, a0y) and which turns at om, al; deflections d, rates dd,
    accelerations ddd along its j axis ((R5), (R6))."""
    ax = a0x - om**2 * x - al * d - 2.0 * om * dd
    ay = a0y + al * x - om**2 * d + ddd
    return -m * ax, -m * ay


class _Link(NamedTuple):
    """One elastic link's data in its chord frame."""

    L: float  # chord length [m]
    m: float  # each mass [kg]
    EI: float  # [N m^2]
    x: np.ndarray  # stations [m]
    K: np.ndarray  # difference matrix 2.82 [1/m^2]


def _links(mech: FourBar, rocker: ElasticRocker) -> tuple[_Link, _Link]:
    """The coupler's and the rocker's ``_Link``."""
    if mech.rayleigh_alpha != 0.0 or mech.rayleigh_beta != 0.0:
        raise ParameterError(
            "the elastic-rocker reference has no damping: give rayleigh_alpha = rayleigh_beta = 0"
        )
    n3, n4 = mech.n_masses, rocker.n_masses
    L3, L4 = mech.L3, mech.lengths[3]
    coupler = _Link(L3, mech.M3 / n3, mech.EI, stations(n3, L3), difference_matrix(n3, L3))
    rock = _Link(
        L4,
        rocker.mass_per_length * L4 / n4,
        rocker.EI,
        stations(n4, L4),
        difference_matrix(n4, L4),
    )
    return coupler, rock


def _forces(c: Chords, cp: _Link, rk: _Link, v, vd, vdd, w, wd, wdd, P):
    """D'Alembert forces of both links and the joint forces for a given pin force P.

    P is the force on the coupler by the rocker at B (global). Returns a dict of the
    D'Alembert forces (Dx, Dy of the coupler, Ex, Ey of the rocker) and of the joint
    forces in the links' frames ((R7)-(R10)): F43, F23 (coupler frame), F34, F14 (rocker
    frame), each an array (x, y)."""
    aAx, aAy = c.aA @ c.e3, c.aA @ c.j3
    Dx, Dy = _dalembert(cp.m, cp.x, v, vd, vdd, aAx, aAy, c.omega3, c.alpha3)
    Ex, Ey = _dalembert(rk.m, rk.x, w, wd, wdd, 0.0, 0.0, c.omega4, c.alpha4)
    F43 = np.array([P @ c.e3, P @ c.j3])  # (R7)
    F23 = -F43 - np.array([Dx.sum(), Dy.sum()])  # (R8): 2.74, 2.76
    F34 = np.array([-P @ c.e4, -P @ c.j4])  # (R7), Newton's third law at B
    F14 = -F34 - np.array([Ex.sum(), Ey.sum()])  # (R8) for the rocker
    return {"Dx": Dx, "Dy": Dy, "Ex": Ex, "Ey": Ey, "F43": F43, "F23": F23, "F34": F34, "F14": F14}


def _pin_force(c: Chords, cp: _Link, rk: _Link, f, v, w) -> np.ndarray:
    """P from the two links' moment balances about their first pins, (R11), given their
    D'Alembert forces: P . j3 = -(1/L3) sum (x Dy - v Dx), P . j4 = (1/L4) sum (xi Ey -
    w Ex)."""
    s3 = -(cp.x @ f["Dy"] - v @ f["Dx"]) / cp.L
    s4 = (rk.x @ f["Ey"] - w @ f["Ex"]) / rk.L
    return np.linalg.solve(np.array([c.j3, c.j4]), np.array([s3, s4]))


def _rigid_forces(c: Chords, cp: _Link, rk: _Link) -> dict:
    """The forces of the rigid linkage (v = w = 0, no deflection rates or accelerations):
    the values the linearised variant gives every force that multiplies a deflection."""
    zero3, zero4 = np.zeros(cp.x.size), np.zeros(rk.x.size)
    args = (zero3, zero3, zero3, zero4, zero4, zero4)
    f0 = _forces(c, cp, rk, *args, np.zeros(2))
    P0 = _pin_force(c, cp, rk, f0, zero3, zero4)
    return _forces(c, cp, rk, *args, P0)


def _cut_moments(x, d, Dy, F0, Dx_d, F0x_d):
    """M_i of (R12) for one link: the moment about the deflected station i of the forces
    on the part between the first pin and the cut (2.78), sagging positive.

    F0 is the force at the first pin (F23 or F14, in the link's frame); ``Dx_d`` and
    ``F0x_d`` are the axial forces that multiply a deflection (the full ones, or their
    rigid-body values in the linearised variant)."""
    n = x.size
    M = np.empty(n)
    for i in range(n):
        s = F0[1] * x[i] - F0x_d * d[i]
        for j in range(i + 1):
            s += (x[i] - x[j]) * Dy[j] - (d[i] - d[j]) * Dx_d[j]
        M[i] = s
    return M


def _residuals(c, cp, rk, v, vd, w, wd, u, rigid):
    """The n3 + 1 + n4 + 1 balances [N m] for the unknowns u = (vdd, wdd, P): (R13), the
    coupler's moment about A, (R14), the rocker's moment about O4. Zero at the solution;
    affine in u. ``rigid``: the rigid-body forces (``_rigid_forces``) for the linearised
    variant, None for all terms."""
    n3, n4 = cp.x.size, rk.x.size
    vdd, wdd, P = u[:n3], u[n3 : n3 + n4], u[n3 + n4 :]
    f = _forces(c, cp, rk, v, vd, vdd, w, wd, wdd, P)
    r = f if rigid is None else rigid
    M3 = _cut_moments(cp.x, v, f["Dy"], f["F23"], r["Dx"], r["F23"][0])
    M4 = _cut_moments(rk.x, w, f["Ey"], f["F14"], r["Ex"], r["F14"][0])
    about_A = cp.L * f["F43"][1] + cp.x @ f["Dy"] - v @ r["Dx"]  # 2.73
    about_O4 = rk.L * f["F34"][1] + rk.x @ f["Ey"] - w @ r["Ex"]
    return np.concatenate([M3 - cp.EI * (cp.K @ v), [about_A], M4 - rk.EI * (rk.K @ w), [about_O4]])


def _state(mech, rocker, v, vd, w, wd):
    """The rocker resolved, the links, and the state as float arrays of the right sizes."""
    rocker = rocker.resolve(mech)
    cp, rk = _links(mech, rocker)
    arrays = [np.asarray(a, dtype=float) for a in (v, vd, w, wd)]
    sizes = (cp.x.size, cp.x.size, rk.x.size, rk.x.size)
    for name, a, n in zip(("v", "vd", "w", "wd"), arrays, sizes):
        if a.shape != (n,):
            raise ParameterError(f"{name} has shape {a.shape}, but the link has {n} masses")
    return rocker, cp, rk, arrays


def system(
    mech: FourBar,
    rocker: ElasticRocker,
    theta2: float,
    v,
    vd,
    w,
    wd,
    linear: bool = False,
    omega2: float | None = None,
):
    """The balances as a dense affine system, A u + r0 = 0, u = (vdd, wdd, P_X, P_Y).

    Rows: the coupler's bending equation at each station (R13), its moment about A, the
    rocker's at each station (R14), its moment about O4; all in N m. The columns are
    central differences of the literal balances with a large step (exact for an affine
    map; the step makes the rounding of r0 negligible).

    Parameters
    ----------
    mech : FourBar
        The linkage and its coupler (undamped).
    rocker : ElasticRocker
        The rocker.
    theta2 : float
        Crank angle [rad].
    v, vd : array_like, shape (n3,)
        Coupler deflections [m] and their rates [m/s].
    w, wd : array_like, shape (n4,)
        Rocker deflections [m] and their rates [m/s].
    linear : bool
        The linearised variant if True.
    omega2 : float or None
        Crank speed [rad/s]; None takes ``mech.omega2``.

    Returns
    -------
    A : ndarray, shape (n3 + n4 + 2, n3 + n4 + 2)
        The matrix [N m per unit of each unknown].
    r0 : ndarray, shape (n3 + n4 + 2,)
        The balances at u = 0 [N m].
    """
    rocker, cp, rk, (v, vd, w, wd) = _state(mech, rocker, v, vd, w, wd)
    c = chords(mech, theta2, omega2)
    size = cp.x.size + rk.x.size + 2
    zero = np.zeros(size)
    rigid = _rigid_forces(c, cp, rk) if linear else None
    r0 = _residuals(c, cp, rk, v, vd, w, wd, zero, rigid)
    big = 1e10
    A = np.empty((size, size))
    for k in range(size):
        e = zero.copy()
        e[k] = big
        A[:, k] = (
            _residuals(c, cp, rk, v, vd, w, wd, e, rigid)
            - _residuals(c, cp, rk, v, vd, w, wd, -e, rigid)
        ) / (2.0 * big)
    return A, r0


def accelerations(
    mech: FourBar,
    rocker: ElasticRocker,
    theta2: float,
    v,
    vd,
    w,
    wd,
    linear: bool = False,
    omega2: float | None = None,
):
    """The deflection accelerations of both links, by a dense solve of ``system``.

    Parameters
    ----------
    mech : FourBar
        The linkage and its coupler (undamped).
    rocker : ElasticRocker
        The rocker.
    theta2 : float
        Crank angle [rad].
    v, vd : array_like, shape (n3,)
        Coupler deflections [m] and their rates [m/s].
    w, wd : array_like, shape (n4,)
        Rocker deflections [m] and their rates [m/s].
    linear : bool
        The linearised variant (forces that multiply a deflection at their rigid-body
        value) if True.
    omega2 : float or None
        Crank speed [rad/s]; None takes ``mech.omega2``, 0 holds the crank.

    Returns
    -------
    vdd : ndarray, shape (n3,)
        Coupler deflection accelerations [m/s^2].
    wdd : ndarray, shape (n4,)
        Rocker deflection accelerations [m/s^2].
    """
    A, r0 = system(mech, rocker, theta2, v, vd, w, wd, linear, omega2)
    u = np.linalg.solve(A, -r0)
    n3 = mech.n_masses
    return u[:n3], u[n3:-2]


class JointForces(NamedTuple):
    """The joint forces of the elastic four-bar [N], [N m].

    ``F23`` and ``F43`` act on the coupler (by the crank at A, by the rocker at B) in the
    coupler frame (x along A -> B, y turned +90 degrees); ``F34`` and ``F14`` act on the
    rocker (by the coupler at B, by the ground at O4) in the rocker frame (x along
    O4 -> B). ``F12`` is the ground's force on the massless crank at O2 (global, equal
    to F23 in the global frame) and ``torque`` the driving torque on the crank,
    counter-clockwise positive. ``theta3``, ``theta4`` are the frames' angles [rad].
    """

    F23: np.ndarray
    F43: np.ndarray
    F34: np.ndarray
    F14: np.ndarray
    F12: np.ndarray
    torque: float
    theta3: float
    theta4: float

    def global_components(self) -> dict[str, np.ndarray]:
        """Each joint force in the global frame (X, Y) [N].

        Returns
        -------
        dict of str to ndarray
            ``"F23"``, ``"F43"``, ``"F34"``, ``"F14"``, ``"F12"``, each of shape (2,).
        """

        def turn(F, th):
            """Frame components at angle th to global ones."""
            return F[0] * np.array([np.cos(th), np.sin(th)]) + F[1] * np.array(
                [-np.sin(th), np.cos(th)]
            )

        return {
            "F23": turn(self.F23, self.theta3),
            "F43": turn(self.F43, self.theta3),
            "F34": turn(self.F34, self.theta4),
            "F14": turn(self.F14, self.theta4),
            "F12": np.array(self.F12, float),
        }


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
    linear: bool = False,
    omega2: float | None = None,
) -> JointForces:
    """The joint forces for given deflections, rates and accelerations of both links.

    The pin force at B from the two links' moment balances about A and O4 (R11), then each
    link's force balance for the force at its first pin (R8), the crank's for O2 (R10).

    Parameters
    ----------
    mech : FourBar
        The linkage and its coupler (undamped).
    rocker : ElasticRocker
        The rocker.
    theta2 : float
        Crank angle [rad].
    v, vd, vdd : array_like, shape (n3,)
        Coupler deflections [m], rates [m/s], accelerations [m/s^2].
    w, wd, wdd : array_like, shape (n4,)
        Rocker deflections [m], rates [m/s], accelerations [m/s^2].
    linear : bool
        The linearised variant if True (the deflections times the rigid-body axial
        D'Alembert forces in (R11)).
    omega2 : float or None
        Crank speed [rad/s]; None takes ``mech.omega2``.

    Returns
    -------
    JointForces
        F23, F43 (coupler frame), F34, F14 (rocker frame), F12 (global), the driving
        torque.
    """
    rocker, cp, rk, (v, vd, w, wd) = _state(mech, rocker, v, vd, w, wd)
    vdd, wdd = np.asarray(vdd, float), np.asarray(wdd, float)
    c = chords(mech, theta2, omega2)
    f = _forces(c, cp, rk, v, vd, vdd, w, wd, wdd, np.zeros(2))
    r = _rigid_forces(c, cp, rk) if linear else f
    P = _pin_force(c, cp, rk, {**f, "Dx": r["Dx"], "Ex": r["Ex"]}, v, w)
    return with_crank(c, _forces(c, cp, rk, v, vd, vdd, w, wd, wdd, P))


def with_crank(c: Chords, f: dict) -> JointForces:
    """The joint forces of the links' balances (``F23``, ``F43``, ``F34``, ``F14`` in their
    frames), with the massless crank's (R10): F12 + F32 = 0 and T + A x F32 = 0, F32 = -F23.

    Parameters
    ----------
    c : Chords
        The rigid loop at the crank angle.
    f : dict
        The links' forces by name, each of shape (2,) [N].

    Returns
    -------
    JointForces
        With F12 (global) and the driving torque.
    """
    F23 = f["F23"][0] * c.e3 + f["F23"][1] * c.j3  # global
    torque = float(c.A[0] * F23[1] - c.A[1] * F23[0])
    return JointForces(
        F23=f["F23"],
        F43=f["F43"],
        F34=f["F34"],
        F14=f["F14"],
        F12=F23,
        torque=torque,
        theta3=c.theta3,
        theta4=c.theta4,
    )


def first_order_rhs(
    mech: FourBar,
    rocker: ElasticRocker,
    nonlinear: bool = True,
    omega2: float | None = None,
    theta2_start: float = 0.0,
):
    """f(t, y) for y = (v, w, vd, wd), for scipy.integrate.solve_ivp.

    Parameters
    ----------
    mech : FourBar
        The linkage and its coupler (undamped).
    rocker : ElasticRocker
        The rocker.
    nonlinear : bool
        All terms, or the linearised variant.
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
    rocker = rocker.resolve(mech)
    n3, n4 = mech.n_masses, rocker.n_masses
    w2 = mech.omega2 if omega2 is None else float(omega2)

    def f(t, y):
        """dy/dt = (vd, wd, vdd, wdd) at time t [s], by ``accelerations``."""
        v, w = y[:n3], y[n3 : n3 + n4]
        vd, wd = y[n3 + n4 : 2 * n3 + n4], y[2 * n3 + n4 :]
        vdd, wdd = accelerations(
            mech, rocker, theta2_start + w2 * t, v, vd, w, wd, not nonlinear, w2
        )
        return np.concatenate([vd, wd, vdd, wdd])

    return f


def rest_matrices(mech: FourBar, rocker: ElasticRocker, theta2: float = 0.0):
    """Mass and stiffness matrices of the linearised linkage held at rest.

    With the crank held (omega2 = 0) A and B stand still, every rigid acceleration and
    rate vanishes, and the linearised balances are linear in (v, w): (vdd, wdd) = J (v, w).
    The mass matrix is that of the lumped masses, diag(m3, ..., m4, ...), and the
    stiffness matrix -mass J, J taken column by column from ``accelerations`` (exact: the
    map is linear). Its eigenvalues against the mass matrix are the squared natural
    frequencies (R16).

    Parameters
    ----------
    mech : FourBar
        The linkage and its coupler.
    rocker : ElasticRocker
        The rocker.
    theta2 : float
        Crank angle at which the crank is held [rad].

    Returns
    -------
    mass : ndarray, shape (n3 + n4, n3 + n4)
        [kg].
    stiffness : ndarray, shape (n3 + n4, n3 + n4)
        [N/m].
    """
    rocker = rocker.resolve(mech)
    cp, rk = _links(mech, rocker)
    n3, n4 = cp.x.size, rk.x.size
    J = np.empty((n3 + n4, n3 + n4))
    zero3, zero4 = np.zeros(n3), np.zeros(n4)
    for k in range(n3 + n4):
        u = np.zeros(n3 + n4)
        u[k] = 1.0
        vdd, wdd = accelerations(
            mech, rocker, theta2, u[:n3], zero3, u[n3:], zero4, linear=True, omega2=0.0
        )
        J[:, k] = np.concatenate([vdd, wdd])
    mass = np.diag(np.concatenate([np.full(n3, cp.m), np.full(n4, rk.m)]))
    return mass, -mass @ J


def rest_energy(mech: FourBar, rocker: ElasticRocker, y) -> float:
    """Kinetic plus bending energy of the linkage held at rest, (R15) [J].

    T = (1/2) sum m3 vd^2 + (1/2) sum m4 wd^2 (with A and B fixed the masses move only
    across their chords), U = (1/2) EI3 sum W_i (K3 v)_i^2 + (1/2) EI4 sum W_j (K4 w)_j^2:
    the integral of EI (d2v/dx2)^2/2 with the curvature of 2.82 at each mass and the
    tributary lengths W (``tributary_lengths``).

    Parameters
    ----------
    mech : FourBar
        The linkage and its coupler.
    rocker : ElasticRocker
        The rocker.
    y : array_like, shape (2 (n3 + n4),)
        The state (v, w, vd, wd) of ``first_order_rhs`` [m], [m/s].

    Returns
    -------
    float
        T + U [J].
    """
    rocker = rocker.resolve(mech)
    cp, rk = _links(mech, rocker)
    n3, n4 = cp.x.size, rk.x.size
    y = np.asarray(y, float)
    v, w = y[:n3], y[n3 : n3 + n4]
    vd, wd = y[n3 + n4 : 2 * n3 + n4], y[2 * n3 + n4 :]
    kinetic = 0.5 * cp.m * (vd @ vd) + 0.5 * rk.m * (wd @ wd)
    U3 = 0.5 * cp.EI * tributary_lengths(n3, cp.L) @ (cp.K @ v) ** 2
    U4 = 0.5 * rk.EI * tributary_lengths(n4, rk.L) @ (rk.K @ w) ** 2
    return float(kinetic + U3 + U4)
