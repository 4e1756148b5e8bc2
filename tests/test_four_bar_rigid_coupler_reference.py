"""The dense reference of the four-bar with a RIGID coupler and an elastic rocker
(``flexmech.verification.four_bar_rigid_coupler``; the rocker's equations:
``docs/elastic_rocker.md``, the coupler's: the module's docstring).

Checked against what it must reduce to or obey, each written here on its own: the rigid
four-bar's Newton-Euler forces as the rocker stiffens; the pinned-pinned lumped beam
(and the continuous one) at rest; on random states, the balances of each part and of the
whole linkage in the global frame with the accelerations taken by finite differences of
positions; the power balance of the driving torque; and the elastic-coupler reference
``four_bar_elastic`` with its coupler held straight.
"""

import math

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st
from scipy.linalg import eigh

from flexmech.errors import ParameterError
from flexmech.model.four_bar import BRANCHES, FourBar
from flexmech.verification import four_bar_elastic as fbe
from flexmech.verification import four_bar_rigid_coupler as rc
from flexmech.verification import reference

from .test_four_bar import branches, lengths


def cross(a, b):
    """z-component of a x b for plane vectors (arrays of shape (..., 2))."""
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


def unit(angle):
    """The unit vector at ``angle`` and the one turned +90 degrees."""
    e = np.array([math.cos(angle), math.sin(angle)])
    return e, np.array([-e[1], e[0]])


def rocker_mass_and_inertia(mech, rocker):
    """M4 = rho4 A4 L4 and the lumped rocker's inertia about O4,
    sum m4 xi_j^2 = M4 L4^2 (1/3 - 1/(12 n4^2))."""
    L4, n4 = mech.lengths[3], rocker.n_masses
    M4 = rocker.rho * rocker.b * rocker.h * L4
    return M4, M4 * L4**2 * (1.0 / 3.0 - 1.0 / (12.0 * n4**2))


def rigid_four_bar(mech, theta2, IG, M4, I4):
    """The rigid four-bar's joint forces by Newton-Euler (no gravity), solved here as a
    4 x 4 linear system in (F23_X, F23_Y, F43_X, F43_Y), global: the coupler's
    F23 + F43 = M3 a_G and (A - G) x F23 + (B - G) x F43 = I_G alpha3 (G the middle of AB),
    the rocker's moment about O4, L4 e4 x (-F43) = I4 alpha4; then the rocker's force
    balance F14 = M4 a_C - F34 (C, its centre of mass, at L4/2 from O4) and the massless
    crank's F12 = F23, T = A x F23. Kinematics from the rigid-rocker reference's own
    2 x 2 solves (``reference._four_bar_solution``). Returns the forces in the frames of
    ``JointForces`` and the torque."""
    L1, L2, L3, L4 = mech.lengths
    w = mech.omega2
    th3, om3, th4, om4, al3, al4 = reference._four_bar_solution(mech, theta2)
    e2, _ = unit(theta2)
    e3, j3 = unit(th3)
    e4, j4 = unit(th4)
    A = L2 * e2
    aA = -L2 * w * w * e2
    aG = aA + 0.5 * L3 * (al3 * j3 - om3 * om3 * e3)
    aC = 0.5 * L4 * (al4 * j4 - om4 * om4 * e4)
    rA, rB = -0.5 * L3 * e3, 0.5 * L3 * e3  # from G

    def moment_row(r):
        """The row of r x F = -r_y F_X + r_x F_Y."""
        return [-r[1], r[0]]

    matrix = np.array(
        [
            [1.0, 0.0, 1.0, 0.0],
            [0.0, 1.0, 0.0, 1.0],
            [*moment_row(rA), *moment_row(rB)],
            [0.0, 0.0, *(-L4 * np.array(moment_row(e4)))],
        ]
    )
    rhs = np.array([mech.M3 * aG[0], mech.M3 * aG[1], IG * al3, I4 * al4])
    F23, F43 = np.split(np.linalg.solve(matrix, rhs), 2)
    F34 = -F43
    F14 = M4 * aC - F34
    return {
        "F23": np.array([F23 @ e3, F23 @ j3]),
        "F43": np.array([F43 @ e3, F43 @ j3]),
        "F34": np.array([F34 @ e4, F34 @ j4]),
        "F14": np.array([F14 @ e4, F14 @ j4]),
        "F12": F23,
        "torque": float(cross(A, F23)),
    }


def quasi_static_rocker(mech, rocker, theta2, rigid):
    """The rocker's deflection under the loads it carries as a rigid body: its lumped
    D'Alembert forces at w = 0 (E_x = m4 omega4^2 xi, E_y = -m4 alpha4 xi) and the rigid
    four-bar's F14 at O4; the bending moment (2.78 on the rocker, from O4) over E4 I4,
    through the difference matrix 2.82. Proportional to 1/E4."""
    c = fbe.chords(mech, theta2)
    n4, L4 = rocker.n_masses, mech.lengths[3]
    m = rocker.rho * rocker.b * rocker.h * L4 / n4
    xi = fbe.stations(n4, L4)
    Ey = -m * c.alpha4 * xi
    F14y = rigid["F14"][1]
    M = np.array([F14y * xi[j] + np.sum((xi[j] - xi[: j + 1]) * Ey[: j + 1]) for j in range(n4)])
    return np.linalg.solve(reference.difference_matrix(n4, L4), M) / rocker.EI


def flat(jf):
    """F23, F43, F34, F14, F12 and the torque in one array."""
    get = jf.__getitem__ if isinstance(jf, dict) else lambda k: getattr(jf, k)
    parts = [get(k) for k in ("F23", "F43", "F34", "F14", "F12")]
    return np.concatenate([*parts, [get("torque")]])


@pytest.mark.parametrize("linear", [False, True])
@pytest.mark.parametrize("theta2", [0.7, 3.0])
@pytest.mark.parametrize("inertia", [None, 0.6])
def test_a_stiff_rocker_gives_the_rigid_four_bars_newton_euler_forces(theta2, linear, inertia):
    """E4 x 1e2, 1e4, 1e6 (n4 = 5): every joint force and the driving torque tend to
    those of the rigid four-bar (``rigid_four_bar``: the rigid coupler of inertia I_G
    about its middle, the rocker rigid of mass M4 and inertia M4 L4^2 (1/3 - 1/(12 n4^2))
    about O4), like 1/E4.

    The rocker's state is its quasi-static deflection (``quasi_static_rocker``), at rest
    relative to it, and wdd comes from ``accelerations``. Not w = 0: there the rocker
    carries no bending moment whatever E4, (R14) makes every cut moment vanish, and its
    masses accelerate as a hinged chain, with no transverse acceleration, wdd = -alpha4
    xi, and no transverse force at B, F34_y = 0 (checked below, to rounding), so that
    limit is singular (docs/elastic_rocker.md, Section 6). At w = wd = wdd = 0, the rigid
    motion itself, ``joint_forces`` gives the rigid forces to rounding.

    Measured, of the largest force: 5.67e-5, 5.67e-7, 5.67e-9 (theta2 = 0.7, I_G =
    M3 L3^2/12), 1.14e-5, 1.14e-7, 1.14e-9 (theta2 = 3.0); 5.43e-5 ... and 1.28e-5 ... with
    I_G = 0.6 M3 L3^2/12: a rate of 1.000 per decade of E4, the linearised variant alike
    to three digits (at a quasi-static state with wd = 0 they differ at second order). The
    rigid motion: 5e-16; the hinged chain's F34_y: 8e-16 of the largest force."""
    mech = FourBar(rocker_n_masses=5)
    n4 = 5
    IG = None if inertia is None else inertia * mech.M3 * mech.L3**2 / 12
    base = rc.resolve_rocker(mech, fbe.ElasticRocker())
    M4, I4 = rocker_mass_and_inertia(mech, base)
    assert I4 == pytest.approx(M4 / n4 * np.sum(fbe.stations(n4, mech.lengths[3]) ** 2))
    rigid = rigid_four_bar(mech, theta2, mech.M3 * mech.L3**2 / 12 if IG is None else IG, M4, I4)
    scale = np.abs(flat(rigid)).max()
    zero = np.zeros(n4)
    exact = rc.joint_forces(mech, base, theta2, zero, zero, zero, linear, coupler_inertia=IG)
    assert np.abs(flat(exact) - flat(rigid)).max() < 1e-13 * scale
    errors = []
    for stiffer in (1e2, 1e4, 1e6):
        rocker = fbe.ElasticRocker(n_masses=n4, E=mech.E * stiffer)
        # The hinged chain at w = 0, whatever E4.
        chain = rc.accelerations(mech, rocker, theta2, zero, zero, linear, coupler_inertia=IG)
        c = fbe.chords(mech, theta2)
        xi = fbe.stations(n4, mech.lengths[3])
        assert np.abs(chain + c.alpha4 * xi).max() < 1e-12 * np.abs(c.alpha4 * xi).max()
        jf = rc.joint_forces(mech, rocker, theta2, zero, zero, chain, linear, coupler_inertia=IG)
        assert abs(jf.F34[1]) < 1e-13 * scale
        assert np.abs(flat(jf) - flat(rigid)).max() > 1e-2 * scale  # not the rigid rocker
        # The stiff rocker at its quasi-static deflection.
        w = quasi_static_rocker(mech, rocker.resolve(mech), theta2, rigid)
        wdd = rc.accelerations(mech, rocker, theta2, w, zero, linear, coupler_inertia=IG)
        jf = rc.joint_forces(mech, rocker, theta2, w, zero, wdd, linear, coupler_inertia=IG)
        errors.append(np.abs(flat(jf) - flat(rigid)).max() / scale)
    rates = np.log10(np.array(errors[:-1]) / np.array(errors[1:])) / 2.0  # per decade of E4
    assert rates == pytest.approx([1.0, 1.0], abs=0.01)
    assert errors[-1] < 1e-8


def continuous_frequency(rocker, L4):
    """The continuous pinned-pinned beam's first frequency pi^2 sqrt(EI4/(rho4 A4 L4^4))."""
    return math.pi**2 * math.sqrt(rocker.EI / (rocker.mass_per_length * L4**4))


def test_at_rest_the_rocker_vibrates_as_a_pinned_lumped_beam_converging_at_order_two():
    """Crank held (omega2 = 0): the linearised rocker is the lumped pinned-pinned beam.

    Its squared frequencies (``rest_matrices``) equal the rocker block's of the
    elastic-coupler reference (``four_bar_elastic.rest_matrices``) and the eigenvalues of
    the rigid-rocker reference's lumped beam (``reference.stiffness_per_mass`` of the
    rocker as a beam, ``FourBar.rocker_beam``), to 1e-9 of the largest (measured 6e-16 and
    3e-16; n4 = 5, h4 = 3 mm, E4 = 200 GPa, omega_1 = 942.8 rad/s; the four-bar's own
    rocker fields are taken up by ``resolve_rocker``), the stiffness matrix is symmetric
    (1.5e-15), and the rigid coupler's inertia does not enter (exactly). The first
    frequency falls short of pi^2 sqrt(E4 I4/(rho4 A4 L4^4)) by 1.043e-2, 2.909e-3,
    7.653e-4 of it at n4 = 8, 16, 32: orders 1.84, 1.93, tending to 2 (as
    docs/elastic_rocker.md, Section 6)."""
    kw = {"rocker_h": 0.003, "rocker_E": 2.0e11}
    n4 = 5
    mech = FourBar(n_masses=3, rocker_n_masses=n4, **kw)
    rocker = fbe.ElasticRocker()  # all from the four-bar's rocker fields
    assert rc.resolve_rocker(mech, rocker) == fbe.ElasticRocker(
        n_masses=n4, E=2.0e11, rho=mech.rho, b=mech.b, h=0.003
    )
    mass, stiff = rc.rest_matrices(mech, rocker)
    assert np.abs(stiff - stiff.T).max() < 1e-13 * np.abs(stiff).max()
    om2 = eigh(stiff, mass, eigvals_only=True)
    other = rc.rest_matrices(mech, rocker, coupler_inertia=5 * mech.M3 * mech.L3**2)
    assert np.abs(other[1] - stiff).max() < 1e-13 * np.abs(stiff).max()
    resolved = rc.resolve_rocker(mech, rocker)
    mass_e, stiff_e = fbe.rest_matrices(mech, resolved, theta2=0.0)
    om2_e = eigh(stiff_e[3:, 3:], mass_e[3:, 3:], eigvals_only=True)
    om2_beam = np.sort(np.linalg.eigvals(reference.stiffness_per_mass(mech.rocker_beam())).real)
    for ref in (om2_e, om2_beam):
        assert np.abs(om2 - ref).max() < 1e-9 * om2.max()
    L4 = mech.lengths[3]
    errors = []
    for n in (8, 16, 32):
        r = fbe.ElasticRocker(n_masses=n, h=0.003, E=2.0e11)
        mass, stiff = rc.rest_matrices(mech, r)
        om1 = math.sqrt(eigh(stiff, mass, eigvals_only=True)[0])
        exact = continuous_frequency(r.resolve(mech), L4)
        errors.append((exact - om1) / exact)
    assert errors == pytest.approx([1.043e-2, 2.909e-3, 7.653e-4], rel=1e-3)
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert orders == pytest.approx([1.84, 1.93], abs=0.01)


#: Long double: 64-bit mantissas on x86-64 (eps 1.1e-19), plain doubles elsewhere.
LONG = np.longdouble
EXTENDED = np.finfo(LONG).eps < 1e-18


def positions(mech, theta2, xi, w):
    """A, B and the rocker's masses O4 + xi_j i4 + w_j j4 (R4), global, in long double:
    the loop closed here on its own, B where the circles about A (radius L3) and O4 (L4)
    meet, on the branch's side of the line from A to O4."""
    L1, L2, L3, L4 = (LONG(x) for x in mech.lengths)
    A = L2 * np.array([np.cos(theta2), np.sin(theta2)])
    O4 = np.array([L1, LONG(0)])
    D = O4 - A
    d = np.sqrt(D @ D)
    a = (L3 * L3 - L4 * L4 + d * d) / (2 * d)
    side = BRANCHES[mech.branch] * np.sqrt(L3 * L3 - a * a) / d
    B = A + a * D / d + side * np.array([-D[1], D[0]])
    e4 = (B - O4) / L4
    j4 = np.array([-e4[1], e4[0]])
    return A, B, O4 + np.outer(xi, e4) + np.outer(w, j4)


def displacements(mech, theta2, s, xi, w, dw):
    """The moves of A, B and the rocker's masses from ``positions`` (theta2, w) to theta2 +
    s, w + dw, global, in long double, each computed as a move, so that its rounding is
    eps |move|, not eps |position| (positions ~ L1 + L4, moves ~ |v| omega2 h). The crank's
    by cos(theta2 + s) - cos(theta2) = -2 sin(s/2) sin(theta2 + s/2) and its like; B's by
    Newton from dB = 0 on the two circles written in the moves (B0 closes the loop to
    rounding): 2 (B0 - A0).(dB - dA) + |dB - dA|^2 = 0, 2 (B0 - O4).dB + |dB|^2 = 0; the
    masses' from (R4): (xi dB + dw j(B0 + dB - O4) + w j(dB)) / L4, j turning by +90
    degrees."""
    L2, L4 = LONG(mech.lengths[1]), LONG(mech.lengths[3])
    A0, B0, _ = positions(mech, theta2, xi, w)
    u, v = B0 - A0, B0 - np.array([LONG(mech.lengths[0]), LONG(0)])
    mid = theta2 + s / 2
    dA = 2 * L2 * np.sin(s / 2) * np.array([-np.sin(mid), np.cos(mid)])
    dB = np.zeros(2, dtype=LONG)
    for _ in range(5):  # quadratic from |dB|/L3 < 2e-3: at rounding after the fourth step
        p, q = u + dB - dA, v + dB
        f = [2 * u @ (dB - dA) + (dB - dA) @ (dB - dA), 2 * v @ dB + dB @ dB]
        det = 2 * (p[0] * q[1] - p[1] * q[0])
        dB = dB - np.array([q[1] * f[0] - p[1] * f[1], p[0] * f[1] - q[0] * f[0]]) / det

    def turned(x):
        """x turned by +90 degrees."""
        return np.array([-x[1], x[0]])

    return dA, dB, (np.outer(xi, dB) + np.outer(dw, turned(v + dB)) + np.outer(w, turned(dB))) / L4


def second_differences(f, h):
    """d^2 f/dt^2 at t = 0 by the seven-point (sixth-order) central difference."""
    stencil = [(-3, 2.0), (-2, -27.0), (-1, 270.0), (0, -490.0), (1, 270.0), (2, -27.0)]
    stencil.append((3, 2.0))
    return sum(c * f(k * h) for k, c in stencil) / (180 * h * h)


# Two that broke the bound when the positions themselves were differenced at omega2 h =
# 0.002 (the docstring): a short crank, by their rounding (a random draw, 1.1e-10; 9.4e-11
# at these rounded values), and lengths at a toggle's margin, by the truncation (1.3e-10).
@example(
    theta2=5.5,
    lengths=(1.75, 0.0625, 1.8125),
    branch="open",
    omega2=49.0,
    n4=1,
    h4=0.00390625,
    E4=2.32e10,
    inertia=2.0,
    seed=14360,
)
@example(
    theta2=0.0,
    lengths=(1.0, 0.85, 1.0),
    branch="crossed",
    omega2=20.0,
    n4=1,
    h4=0.0015,
    E4=2e10,
    inertia=1.0,
    seed=0,
)
@settings(max_examples=30, deadline=None)
@given(
    theta2=st.floats(0.0, 2 * math.pi),
    lengths=lengths(),
    branch=branches,
    omega2=st.floats(20.0, 100.0),
    n4=st.integers(1, 7),
    h4=st.floats(0.0015, 0.004),
    E4=st.floats(2e10, 2e11),
    inertia=st.floats(0.2, 3.0),
    seed=st.integers(0, 2**32 - 1),
)
def test_the_joint_forces_balance_every_part_of_the_linkage(
    theta2, lengths, branch, omega2, n4, h4, E4, inertia, seed
):
    """On random states of the nonlinear model (the lengths and branches of
    tests/test_four_bar.py), with ``joint_forces`` at wdd from ``accelerations``, every
    balance written in the global frame, the accelerations taken by sixth-order finite
    differences in time of positions (``positions``: the loop closed anew, the rocker's
    masses along (R4) with the deflections' Taylor polynomials, the coupler's centre
    G = (A + B)/2, alpha3 = i3 x d^2 i3/dt^2), not from the frames' formulas (R6), (C1):

    - Newton's third law at B: F43 (coupler frame) = -F34 (rocker frame);
    - the rigid coupler: F23 + F43 = M3 a_G, (A - G) x F23 + (B - G) x F43 = I_G alpha3;
    - the rocker's force balance and its moment balance about O4;
    - the massless crank: F12 = F23, T = A x F23;
    - the whole linkage: F12 + F14 and every D'Alembert force vanish, and so do their
      moments about O2 with the driving torque;
    - the rocker's bending equation at each station, its moment now taken from the part
      beyond the cut (towards B), the solve having used the part before it.

    Each to 1e-10 of the largest term in its sum (a moment's size |arm| |force|; 1e-7
    where long double is a double). The differences are of the moves from the present
    positions (``displacements``), not of the positions: positions rounded to eps |r|
    (|r| ~ L1 + L4) put up to eps (sum |c|/180 = 6.04) |r| / h^2 into a second difference,
    which beside the accelerations of a short crank (~ L2 omega2^2, less where they
    cancel) need not be small: in the first @example, 2e-10 m/s^2 (|r| ~ 0.5 m, eps
    1.1e-19, omega2 h = 0.002) against the rocker mass's 0.40 m/s^2 gave 9.4e-11 of the
    rocker's forces (F34, 0.088 N, the largest; 2.9e-10 at half the step). A move ~ |k| h
    |v| rounded to eps of itself puts in only eps (sum |c k|/180 = 3.67) |v| / h, so the
    step is set by the truncation, ~ h^6 |d^8 r/dt^8| / 560, largest where the lengths
    come nearest a toggle (the second @example, at the bounds of ``lengths``): 1.3e-10 at
    omega2 h = 0.002, 64 times less per halving, so omega2 h = 0.0005: 3e-14, the moves'
    rounding ~ 1e-13 of a balance (|v| ~ 20 m/s). Measured: at most 1.1e-13 over 4000
    random states, 1.3e-14 over 300 (the third law: 6e-16, the crank's: 0); with doubles
    and the same step, 7.7e-11."""
    L1, L2, L4 = lengths
    mech = FourBar(length_ratio=L2, ground_ratio=L1, rocker_ratio=L4, branch=branch, omega2=omega2)
    rocker = fbe.ElasticRocker(n_masses=n4, h=h4, E=E4).resolve(mech)
    IG = inertia * mech.M3 * mech.L3**2 / 12
    rng = np.random.default_rng(seed)
    w, wd = 3e-3 * mech.L3 * rng.standard_normal(n4), rng.standard_normal(n4)
    wdd = rc.accelerations(mech, rocker, theta2, w, wd, coupler_inertia=IG)
    jf = rc.joint_forces(mech, rocker, theta2, w, wd, wdd, coupler_inertia=IG)
    g = jf.global_components()
    xi = fbe.stations(n4, mech.lengths[3])
    h = LONG(0.0005) / LONG(omega2)

    def at(t):
        """The moves of A, B and the rocker's masses from now to time t from now."""
        return displacements(mech, theta2, omega2 * t, xi, w, wd * t + wdd * t * t / 2)

    A, B, r4 = (np.asarray(x, float) for x in positions(mech, theta2, xi, w))
    O4 = np.array([mech.lengths[0], 0.0])
    G = 0.5 * (A + B)
    a4 = np.asarray(second_differences(lambda t: at(t)[2], h), float)
    aG = np.asarray(second_differences(lambda t: 0.5 * (at(t)[0] + at(t)[1]), h), float)
    e3dd = np.asarray(second_differences(lambda t: (at(t)[1] - at(t)[0]) / LONG(mech.L3), h), float)
    alpha3 = float(cross((B - A) / mech.L3, e3dd))
    m4 = rocker.mass_per_length * mech.lengths[3] / n4
    D3, D4 = (-mech.M3 * aG)[None, :], -m4 * a4
    C3 = np.array([-IG * alpha3])
    tol = 1e-10 if EXTENDED else 1e-7

    def forces(F):
        """Forces (k, 2) as a term of ``zero``: their values and sizes."""
        return F, np.linalg.norm(F, axis=-1)

    def moments(arms, F):
        """The moments of forces F (k, 2) at arms (k, 2), and |arm| |F|."""
        return cross(arms, F), np.linalg.norm(arms, axis=-1) * np.linalg.norm(F, axis=-1)

    def zero(terms, tol=tol):
        """The terms, each (values, sizes), add up to zero to tol of the largest size."""
        total = sum(values.sum(axis=0) for values, _ in terms)
        scale = max(sizes.max() for _, sizes in terms if sizes.size)
        assert np.abs(total).max() <= tol * scale, (total, scale)

    couple = (C3, np.abs(C3))
    F43, F34, F23, F14, F12 = (g[k][None, :] for k in ("F43", "F34", "F23", "F14", "F12"))
    A, B, O4, G = A[None, :], B[None, :], O4[None, :], G[None, :]
    zero([forces(F43), forces(F34)], tol=1e-14)  # third law
    zero([forces(F23), forces(F43), forces(D3)])  # the coupler's forces
    zero([moments(A - G, F23), moments(B - G, F43), couple])  # the coupler about G
    zero([forces(F14), forces(F34), forces(D4)])  # the rocker's forces
    zero([moments(B - O4, F34), moments(r4 - O4, D4)])  # the rocker about O4
    zero([forces(F12), forces(F14), forces(D3), forces(D4)])  # the whole linkage
    torque = (np.array([jf.torque]), np.abs([jf.torque]))
    zero([torque, moments(O4, F14), moments(G, D3), couple, moments(r4, D4)])
    zero([forces(F12), forces(-F23)], tol=1e-14)  # the massless crank: F12 + F32 = 0
    zero([torque, moments(A, -F23)])  # and T + A x F32 = 0
    # Bending moments from the far side of each cut (sagging positive: the moment on the
    # near part, = that of the far part's forces about the cut).
    elastic = rocker.EI * (reference.difference_matrix(n4, mech.lengths[3]) @ w)
    for i in range(n4):
        far = [moments(r4[i + 1 :] - r4[i], D4[i + 1 :]), moments(B - r4[i], F34)]
        zero([*far, (-elastic[i : i + 1], np.abs(elastic[i : i + 1]))])


def kinetic_energy(mech, theta2, IG, I4):
    """The rigid linkage's kinetic energy [J]: the coupler's (1/2) M3 |v_G|^2 +
    (1/2) I_G omega3^2 and the rigid rocker's (1/2) I4 omega4^2 about O4 (the crank is
    massless), from the rigid-rocker reference's kinematics."""
    L2, L3 = mech.L2, mech.L3
    th3, om3, _, om4, _, _ = reference._four_bar_solution(mech, theta2)
    _, j2 = unit(theta2)
    _, j3 = unit(th3)
    vG = L2 * mech.omega2 * j2 + 0.5 * L3 * om3 * j3
    return 0.5 * mech.M3 * (vG @ vG) + 0.5 * IG * om3**2 + 0.5 * I4 * om4**2


def test_the_driving_torque_delivers_the_rate_of_change_of_the_kinetic_energy():
    """T2 omega2 = dT/dt of the rigid linkage (no gravity, no damping, a massless crank
    at constant speed): the torque of ``joint_forces`` with a stiff rocker (E4 x 1e6, at
    its quasi-static deflection, wdd from ``accelerations``; at w = 0 the rocker is a
    hinged chain, see the first test) against omega2 dT/dtheta2 by a sixth-order central
    difference in theta2 (step 0.01 rad: truncation ~ 1e-13), I_G = 0.8 M3 L3^2/12, at 12
    crank angles. To 1e-6 of the largest |T2 omega2| (38.6 W); measured 5.7e-9 (the stiff
    rocker's own 1/E4 deviation; the rigid motion w = wd = wdd = 0 gives 2.8e-11, the
    differences' truncation: 1.8e-9 with a step of 0.02 rad, 64 times more)."""
    mech = FourBar(rocker_n_masses=6)
    IG = 0.8 * mech.M3 * mech.L3**2 / 12
    rocker = fbe.ElasticRocker(n_masses=6, E=mech.E * 1e6).resolve(mech)
    M4, I4 = rocker_mass_and_inertia(mech, rocker)
    zero = np.zeros(6)
    power, exact, rate = [], [], []
    dth = 0.01
    weights = [(1, 45.0), (2, -9.0), (3, 1.0)]
    for theta2 in np.linspace(0.0, 2 * math.pi, 12, endpoint=False):
        rigid = rigid_four_bar(mech, theta2, IG, M4, I4)
        w = quasi_static_rocker(mech, rocker, theta2, rigid)
        wdd = rc.accelerations(mech, rocker, theta2, w, zero, coupler_inertia=IG)
        jf = rc.joint_forces(mech, rocker, theta2, w, zero, wdd, coupler_inertia=IG)
        power.append(jf.torque * mech.omega2)
        jf0 = rc.joint_forces(mech, rocker, theta2, zero, zero, zero, coupler_inertia=IG)
        exact.append(jf0.torque * mech.omega2)
        dT = sum(
            c
            * (
                kinetic_energy(mech, theta2 + k * dth, IG, I4)
                - kinetic_energy(mech, theta2 - k * dth, IG, I4)
            )
            for k, c in weights
        ) / (60.0 * dth)
        rate.append(mech.omega2 * dT)
    power, exact, rate = np.array(power), np.array(exact), np.array(rate)
    assert np.abs(power - rate).max() < 1e-6 * np.abs(power).max()
    assert np.abs(exact - rate).max() < 1e-9 * np.abs(power).max()
    assert np.abs(power).max() > 1.0  # not trivially small: some watts


@pytest.mark.parametrize("linear", [False, True])
def test_with_its_coupler_held_straight_the_elastic_coupler_reference_agrees(linear):
    """``four_bar_elastic`` with the coupler at v = vd = vdd = 0 (a straight lumped bar of
    n3 masses, inertia about its middle M3 L3^2 (1 - 1/n3^2)/12) is this linkage with that
    I_G: its joint forces equal ``joint_forces``'s, and this module's (wdd, P) satisfy its
    rocker's balances (R14), (R9) and its coupler's moment about A, to 1e-12 of their
    largest term (measured: forces 4e-17, balances 3e-16), nonlinear and linearised (the
    latter checks the rigid-body values given to the forces that multiply a deflection).
    Its coupler's own bending rows are not satisfied (6e-3 of their terms at least): held
    straight, the lumped coupler would bend."""
    n3, n4 = 4, 5
    mech = FourBar(n_masses=n3)
    rocker = fbe.ElasticRocker(n_masses=n4, E=1e11)
    IG = mech.M3 * mech.L3**2 * (1 - 1 / n3**2) / 12
    rng = np.random.default_rng(3)
    v = np.zeros(n3)
    for theta2 in (0.4, 2.2, 4.9):
        w, wd = 1e-3 * rng.standard_normal(n4), 0.5 * rng.standard_normal(n4)
        wdd = rc.accelerations(mech, rocker, theta2, w, wd, linear, coupler_inertia=IG)
        mine = rc.joint_forces(mech, rocker, theta2, w, wd, wdd, linear, coupler_inertia=IG)
        theirs = fbe.joint_forces(mech, rocker, theta2, v, v, w, wd, v, wdd, linear)
        scale = np.abs(flat(theirs)).max()
        assert np.abs(flat(mine) - flat(theirs)).max() < 1e-12 * scale
        A, r0 = fbe.system(mech, rocker, theta2, v, v, w, wd, linear)
        P = mine.global_components()["F43"]
        residual = A @ np.concatenate([v, wdd, P]) + r0
        size = np.abs(A) @ np.abs(np.concatenate([v, wdd, P])) + np.abs(r0)  # the terms'
        assert np.abs(residual[n3:] / size[n3:]).max() < 1e-12
        assert np.abs(residual[:n3] / size[:n3]).min() > 1e-3


def test_the_rocker_is_resolved_without_the_couplers_masses_and_bad_input_is_refused():
    """A rocker field left None takes the four-bar's rocker field, else the coupler's; the
    number of masses never the coupler's n_masses."""
    mech = FourBar(n_masses=5, rocker_n_masses=3, rocker_b=0.02, h=0.003)
    rocker = rc.resolve_rocker(mech, fbe.ElasticRocker(E=1e11))
    assert (rocker.n_masses, rocker.E, rocker.rho, rocker.b, rocker.h) == (
        3,
        1e11,
        2770.0,
        0.02,
        0.003,
    )
    assert rc.accelerations(mech, fbe.ElasticRocker(), 1.0, np.zeros(3), np.zeros(3)).shape == (3,)
    with pytest.raises(ParameterError, match="n_masses is not set"):
        rc.resolve_rocker(FourBar(), fbe.ElasticRocker())
    with pytest.raises(ParameterError, match="no damping"):
        rc.accelerations(
            FourBar(rayleigh_alpha=1.0), fbe.ElasticRocker(n_masses=2), 0.0, [0, 0], [0, 0]
        )
    with pytest.raises(ParameterError, match="shape"):
        rc.accelerations(mech, fbe.ElasticRocker(), 0.0, np.zeros(4), np.zeros(4))
    with pytest.raises(ParameterError, match="coupler_inertia"):
        rc.accelerations(
            mech, fbe.ElasticRocker(), 0.0, np.zeros(3), np.zeros(3), coupler_inertia=-1.0
        )
