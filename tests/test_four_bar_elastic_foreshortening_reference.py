"""The foreshortening model of the four-bar whose coupler AND rocker are elastic
(``flexmech.verification.four_bar_elastic_foreshortening``): a dense reference, checked
here against what it must reduce to or obey, not against a kernel.

1. without foreshortening it is the thesis model of ``verification.four_bar_elastic``
   (its own circle intersection, closed-form rates and solve);
2. B closes the loop on both shortened chords, and the masses lie on the inextensible
   segments the model assumes;
3. its velocities and accelerations are the time derivatives of its positions (central
   differences along a prescribed motion, at second order);
4. the joint forces balance each link, the pin B and the whole linkage, and the bending
   equation holds with the moment taken from either side of each cut;
5. the crank's power is the rate of the kinetic and elastic energy plus the power each
   link's geometry leaves over (derived in ``test_the_crank_power_...``);
6. with a stiff rocker it is the rigid-rocker foreshortening reference
   (``verification.foreshortening``) of the same mass and inertia about O4, like 1/E4.
"""

import math

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st
from scipy.integrate import solve_ivp

from flexmech.errors import ParameterError
from flexmech.model.four_bar import BRANCHES, FourBar
from flexmech.model.lumped import pinned_beam_frequencies
from flexmech.verification import foreshortening as fs
from flexmech.verification import four_bar_elastic as fbe
from flexmech.verification import four_bar_elastic_foreshortening as fef
from flexmech.verification.reference import difference_matrix

from .test_elastic_rocker import elastic_four_bar, rigid_equivalent
from .test_four_bar import branches, lengths

#: Crank-rockers and a double-crank (Grashof, away from their toggles; ``FourBar``
#: validates them), with different rockers (sections, materials, n4) and speeds.
GEOMETRIES = {
    "crank-rocker": dict(n_masses=7, rocker_n_masses=5),
    "crank-rocker, long stiff rocker": dict(
        n_masses=5,
        rocker_n_masses=6,
        length_ratio=0.4,
        ground_ratio=1.5,
        rocker_ratio=1.1,
        rocker_h=0.003,
        rocker_E=1.2e11,
        omega2=80.0,
    ),
    "double-crank": dict(
        n_masses=4,
        rocker_n_masses=3,
        length_ratio=0.6,
        ground_ratio=0.3,
        rocker_ratio=0.8,
        rocker_b=0.015,
        omega2=40.0,
    ),
}

CASES = [(g, b) for g in GEOMETRIES for b in sorted(BRANCHES)]


def four_bar(geometry, branch):
    """The case of ``GEOMETRIES`` on the given branch (its Grashof class as named) and
    its rocker."""
    mech = FourBar(branch=branch, **GEOMETRIES[geometry])
    assert mech.grashof == geometry.split(",")[0]
    return mech, fef.rocker_of(mech)


def cross(a, b):
    """z-component of a x b for plane vectors (arrays of shape (..., 2))."""
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


def perp(a):
    """a turned +90 degrees (arrays of shape (..., 2))."""
    return np.stack([-a[..., 1], a[..., 0]], axis=-1)


def vibrating(beam, rng):
    """A link's state: its first three sine modes with random amplitudes of 0.5 % to 1 %
    of its length (slopes up to 0.03), falling as 1/k^2, of random signs, each moving at
    its own pinned-beam frequency, plus 1e-4 of that at every station. ``beam`` is the
    coupler (the FourBar) or ``mech.rocker_beam()``."""
    n, L = beam.n_masses, beam.L3
    k = np.arange(1, 4)
    shapes = np.sin(np.outer(fbe.stations(n, L) / L, np.pi * k))
    scale = 0.01 * L / k**2

    def amplitudes():
        """Three of 0.5 to 1, of random signs."""
        return rng.uniform(0.5, 1.0, 3) * rng.choice([-1.0, 1.0], 3)

    q = shapes @ (scale * amplitudes())
    qd = shapes @ (scale * pinned_beam_frequencies(beam, 3) * amplitudes())
    q += 1e-4 * np.abs(q).max() * rng.normal(size=n)
    qd += 1e-4 * np.abs(qd).max() * rng.normal(size=n)
    return q, qd


def state(mech, rng):
    """(v, vd, w, wd): both links vibrating (``vibrating``)."""
    return (*vibrating(mech, rng), *vibrating(mech.rocker_beam(), rng))


def slopes(n, L, q):
    """(node spacings h, slopes dq/dx of the segments) of the piecewise-linear q through
    the nodes 0, x_1..x_n, L with q = 0 at both pins."""
    h = np.diff(np.concatenate([[0.0], fbe.stations(n, L), [L]]))
    return h, np.diff(np.concatenate([[0.0], q, [0.0]])) / h


def random_four_bar(n3, n4, lengths, branch, omega2, stiffer, thicker):
    """A valid four-bar of ``tests.test_four_bar.lengths`` with its elastic rocker."""
    mech = elastic_four_bar(n3, n4, lengths, branch, omega2, stiffer, thicker)
    return mech, fef.rocker_of(mech)


FOUR_BARS = dict(
    n3=st.integers(1, 8),
    n4=st.integers(1, 8),
    theta2=st.floats(0.0, 2 * math.pi),
    lengths=lengths(),
    branch=branches,
    omega2=st.floats(5.0, 150.0),
    stiffer=st.floats(0.3, 3.0),
    thicker=st.floats(0.6, 1.6),
    seed=st.integers(0, 2**32 - 1),
)


# 1. The thesis model ---------------------------------------------------------------------


@settings(max_examples=100, deadline=None)
@given(**FOUR_BARS)
def test_without_foreshortening_it_is_the_thesis_reference(
    n3, n4, theta2, lengths, branch, omega2, stiffer, thicker, seed
):
    """With u = delta = 0 (c3 = L3, c4 = L4, no relative axial motion) the free bodies are
    the thesis model's, which ``four_bar_elastic.accelerations`` / ``joint_forces`` solve
    by their own route (closed-form rates (R2), (R3), the moments assembled by loops):
    equal to 1e-12 of the largest entry, both links' accelerations and the eight joint
    forces with F12 and the torque, at the solution and at a random trial (so that a
    difference in the forces is not hidden behind one in the solve). Measured over 400
    random examples: at most 3.3e-14 (accelerations), 3.3e-15 (forces), 3.2e-15 of L2 times
    the largest force (torque). At rest (v = w = 0, no rates) the foreshortening model is
    that one too: c = L, dc/dt = d2c/dt2 = 0 (measured 4.0e-14)."""
    mech, rocker = random_four_bar(n3, n4, lengths, branch, omega2, stiffer, thicker)
    rng = np.random.default_rng(seed)
    v, vd, w, wd = state(mech, rng)
    ours = np.concatenate(fef.accelerations(mech, rocker, theta2, v, vd, w, wd, False))
    thesis = fbe.accelerations(mech, rocker, theta2, v, vd, w, wd)
    assert np.abs(ours - np.concatenate(thesis)).max() <= 1e-12 * np.abs(ours).max()
    trial = (rng.normal(size=n3), rng.normal(size=n4))
    scale = np.abs(ours).max()
    for vdd, wdd in (thesis, (scale * trial[0], scale * trial[1])):
        a = fef.joint_forces(mech, rocker, theta2, v, vd, w, wd, vdd, wdd, False)
        b = fbe.joint_forces(mech, rocker, theta2, v, vd, w, wd, vdd, wdd)
        fa = np.concatenate([a.F23, a.F43, a.F34, a.F14, a.F12])
        fb = np.concatenate([b.F23, b.F43, b.F34, b.F14, b.F12])
        assert np.abs(fa - fb).max() <= 1e-12 * np.abs(fb).max()
        arm = mech.L2 * np.abs(fb).max()
        assert abs(a.torque - b.torque) <= 1e-12 * arm
        assert (a.theta3, a.theta4) == pytest.approx((b.theta3, b.theta4), abs=1e-14)
    z3, z4 = np.zeros(n3), np.zeros(n4)
    rest = np.concatenate(fef.accelerations(mech, rocker, theta2, z3, z3, z4, z4, True))
    rest_thesis = np.concatenate(fbe.accelerations(mech, rocker, theta2, z3, z3, z4, z4))
    assert np.abs(rest - rest_thesis).max() <= 1e-12 * np.abs(rest_thesis).max()


@pytest.mark.parametrize("geometry, branch", CASES)
def test_with_foreshortening_it_is_another_model(geometry, branch):
    """On vibrating states (both links at up to 1 % of their length in their first modes)
    the foreshortening model's accelerations differ from the thesis model's by more than
    1e-4 of the largest (measured 5.0e-3 ... 6.4e-2), and each link's shortening alone
    moves them: with only the coupler vibrating (w = wd = 0), or only the rocker (v = vd =
    0), they still differ by more than that (measured 3.6e-3 ... 5.8e-2 and 2.2e-3 ...
    8.6e-2)."""
    mech, rocker = four_bar(geometry, branch)
    rng = np.random.default_rng(len(geometry) + 3 * len(branch))
    z3, z4 = np.zeros(mech.n_masses), np.zeros(mech.rocker_n_masses)
    for theta2 in rng.uniform(0, 2 * math.pi, 2):
        v, vd, w, wd = state(mech, rng)
        for args, bound in (
            ((v, vd, w, wd), 1e-4),
            ((v, vd, z4, z4), 1e-4),
            ((z3, z3, w, wd), 1e-4),
        ):
            full = np.concatenate(fef.accelerations(mech, rocker, theta2, *args))
            thesis = np.concatenate(fef.accelerations(mech, rocker, theta2, *args, False))
            assert np.abs(full - thesis).max() > bound * np.abs(thesis).max()


# 2. The loop closure ---------------------------------------------------------------------


@settings(max_examples=100, deadline=None)
@given(**FOUR_BARS)
@example(
    n3=1,
    n4=1,
    theta2=0.0,
    lengths=(1.2, 0.3, 0.9),
    branch="crossed",
    omega2=50.0,
    stiffer=1.0,
    thicker=1.0,
    seed=0,
)
def test_b_closes_the_loop_on_both_shortened_chords(
    n3, n4, theta2, lengths, branch, omega2, stiffer, thicker, seed
):
    """B of ``positions`` is at the chord c3 = L3 - 1/2 sum h s^2 from A and at c4 =
    L4 - 1/2 sum h s^2 from O4 (each computed here from the slopes of the link's
    piecewise-linear deflection), on the branch's side of the line A -> O4 (open: left,
    cross product > 0). Each link's masses sit at q_i off its chord and at X_i = x_i - u_i
    along it (u_i = 1/2 sum_{k <= i} h_k s_k^2), so each segment between nodes is (h (1 -
    s^2/2), h s) in its chord frame, of length h sqrt(1 + s^4/4) exactly. ``chords`` and
    ``joint_forces`` report the same chords and angles. All to 1e-13 of L3 (measured over
    400 random examples: below 7.3e-16); each chord is shorter than its length by 1e4
    times that or more (measured: 3.2e-5 ... 3.1e-4 of it)."""
    mech, rocker = random_four_bar(n3, n4, lengths, branch, omega2, stiffer, thicker)
    L1, L2, L3, L4 = mech.lengths
    A = L2 * np.array([math.cos(theta2), math.sin(theta2)])
    O4 = np.array([L1, 0.0])
    v, vd, w, wd = state(mech, np.random.default_rng(seed))
    r3, r4, B = fef.positions(mech, rocker, theta2, v, w)
    tol = 1e-13 * L3
    loop = fef.chords(mech, rocker, theta2, v, vd, w, wd, np.zeros(n3), np.zeros(n4))
    for first, end, q, n, L, c, r in (
        (A, B, v, n3, L3, loop.c3, r3),
        (O4, B, w, n4, L4, loop.c4, r4),
    ):
        h, s = slopes(n, L, q)
        chord = L - 0.5 * np.sum(h * s * s)
        assert L - chord > 1e4 * tol
        assert abs(np.hypot(*(end - first)) - chord) <= tol
        assert abs(c - chord) <= tol
        e = (end - first) / np.hypot(*(end - first))
        assert np.abs(cross(e, r - first) - q).max() <= tol
        X = fbe.stations(n, L) - np.cumsum(0.5 * h * s * s)[:-1]
        assert np.abs((r - first) @ e - X).max() <= tol
        nodes = np.vstack([first, r, end])
        segments = np.hypot(*np.diff(nodes, axis=0).T)
        assert np.abs(segments - h * np.sqrt(1 + s**4 / 4)).max() <= tol
    assert BRANCHES[branch] * cross(O4 - A, B - A) > 0
    assert np.abs(loop.B - B).max() <= tol
    assert np.abs(loop.A + loop.c3 * loop.e3 - (loop.O4 + loop.c4 * loop.e4)).max() <= tol
    jf = fef.joint_forces(mech, rocker, theta2, v, vd, w, wd, np.zeros(n3), np.zeros(n4))
    assert (jf.theta3, jf.theta4) == (loop.theta3, loop.theta4)
    assert math.atan2(*(B - A)[::-1]) == pytest.approx(loop.theta3, abs=1e-14)
    assert math.atan2(*(B - O4)[::-1]) == pytest.approx(loop.theta4, abs=1e-14)


# 3. The rates against differences of the positions --------------------------------------


def trajectory_differences(mech, rocker, theta0, state0, rates0, tau):
    """Central differences, step tau [s], of the masses' and B's positions along
    theta2 = theta0 + omega2 t, q(t) = q0 + qd0 t + qdd0 t^2/2 for both links: the
    velocities and accelerations at t = 0 of the rows (coupler's masses, rocker's, B)."""
    (v0, vd0, w0, wd0), (vdd0, wdd0) = state0, rates0
    at = []
    for t in (-tau, 0.0, tau):
        r3, r4, B = fef.positions(
            mech,
            rocker,
            theta0 + mech.omega2 * t,
            v0 + vd0 * t + vdd0 * t * t / 2,
            w0 + wd0 * t + wdd0 * t * t / 2,
        )
        at.append(np.vstack([r3, r4, B]))
    return (at[2] - at[0]) / (2 * tau), (at[2] - 2 * at[1] + at[0]) / tau**2


@pytest.mark.parametrize("geometry, branch", CASES)
def test_the_rates_are_the_derivatives_of_the_positions(geometry, branch):
    """Along a prescribed motion through a vibrating state (its v, dv/dt, w, dw/dt, and
    the solved accelerations), the velocities and accelerations of every mass and of B
    that the model implies (``velocities``, ``global_accelerations``: the chord frames'
    formulas, with the loop's rates and accelerations from the 2 x 2 solves that carry
    dc/dt, d2c/dt2 and the Coriolis terms 2 (dc/dt) omega perp(e)) equal central
    differences of ``positions``, which close the loop from the deflections alone. B's
    from the rocker's side (dc4/dt e4 + c4 omega4 perp(e4), and d2c4/dt2 e4 + 2 dc4/dt
    omega4 perp(e4) + c4 alpha4 perp(e4) - c4 omega4^2 e4) equal the coupler side's to
    rounding (1e-12; measured 8e-15).

    Central differences err by tau^2 f'''/6 and tau^2 f''''/12: at omega2 tau = 2e-3 and
    1e-3 the gap falls by 4 (observed order 2.0000 ... 2.0001, asserted in [1.9, 2.1]) and
    is below 1e-3 of the largest velocity or acceleration (measured: up to 7.4e-5 and
    1.5e-4), and Richardson's (4 D(tau/2) - D(tau))/3 meets the implied rates to 1e-8 of
    the largest (measured: below 3.5e-10). A missing or wrong term (a chord's d2c/dt2 or
    Coriolis term in alpha3, alpha4; L in the place of c; the masses' relative axial
    terms) leaves a gap of that term's size, which does not fall with tau."""
    mech, rocker = four_bar(geometry, branch)
    rng = np.random.default_rng(3 + len(geometry) + len(branch))
    for theta0 in rng.uniform(0, 2 * math.pi, 2):
        s0 = state(mech, rng)
        rates0 = fef.accelerations(mech, rocker, theta0, *s0)
        v3, v4, vB = fef.velocities(mech, rocker, theta0, *s0)
        a3, a4, aB = fef.global_accelerations(mech, rocker, theta0, *s0, *rates0)
        c = fef.chords(mech, rocker, theta0, *s0, *rates0)
        vB4 = c.c4_rate * c.e4 + c.c4 * c.omega4 * c.j4
        aB4 = (c.c4_acceleration - c.c4 * c.omega4**2) * c.e4 + (
            c.c4 * c.alpha4 + 2 * c.c4_rate * c.omega4
        ) * c.j4
        assert np.abs(vB - vB4).max() <= 1e-12 * np.abs(vB).max()
        assert np.abs(aB - aB4).max() <= 1e-12 * np.abs(aB).max()
        implied = (np.vstack([v3, v4, vB]), np.vstack([a3, a4, aB]))
        differences = [
            trajectory_differences(mech, rocker, theta0, s0, rates0, tau)
            for tau in np.array([2e-3, 1e-3]) / mech.omega2
        ]
        for q in (0, 1):  # velocities, accelerations
            scale = np.abs(implied[q]).max()
            coarse, fine = (np.abs(d[q] - implied[q]).max() for d in differences)
            richardson = (4 * differences[1][q] - differences[0][q]) / 3
            assert coarse <= 1e-3 * scale, (q, coarse / scale)
            assert 1.9 <= math.log2(coarse / fine) <= 2.1, (q, math.log2(coarse / fine))
            assert np.abs(richardson - implied[q]).max() <= 1e-8 * scale, q


# 4. The balances of the solved motion ----------------------------------------------------


@settings(max_examples=100, deadline=None)
@given(foreshortening=st.booleans(), **FOUR_BARS)
def test_the_solved_motion_satisfies_the_balances(
    foreshortening, n3, n4, theta2, lengths, branch, omega2, stiffer, thicker, seed
):
    """In the global frame, with the solved accelerations, the masses' accelerations of
    ``global_accelerations`` (checked against the positions in test 3) and the joint
    forces of ``joint_forces`` turned into the global frame:

    - Newton's third law at the massless pin B: F43 + F34 = 0;
    - each link's forces, sum m a = F23 + F43 (coupler), F14 + F34 (rocker), and moments
      about its first pin, sum (r - A) x m a = (B - A) x F43, sum (q - O4) x m a =
      (B - O4) x F34, at the deformed positions of ``positions``;
    - the whole linkage through the massless crank: F12 + F14 = sum m a over both links,
      and about O2 torque + O4 x F14 = sum r x m a;
    - the bending equation EI (K q)_i = M_i of each link at each mass, M_i = sum
      (r_i - r_j) x G_j over the forces G_j at r_j on the part between its first pin and
      the cut (the pin's force, -m a_j, j <= i: 2.78's sagging sign), and minus the same
      sum over the part beyond the cut (-m a_j, j > i, and the force at B).

    Each to 1e-12 of the sum of the magnitudes of its terms (a moment's as |arm| |force|);
    measured over 400 random examples: at most 2.6e-15. The bending moments are 2.8e-6 ...
    0.50 of that sum."""
    mech, rocker = random_four_bar(n3, n4, lengths, branch, omega2, stiffer, thicker)
    rng = np.random.default_rng(seed)
    s0 = state(mech, rng)
    v, _, w, _ = s0
    rates = fef.accelerations(mech, rocker, theta2, *s0, foreshortening)
    jf = fef.joint_forces(mech, rocker, theta2, *s0, *rates, foreshortening)
    g = jf.global_components()
    a3, a4, _ = fef.global_accelerations(mech, rocker, theta2, *s0, *rates, foreshortening)
    r3, r4, B = fef.positions(mech, rocker, theta2, v, w, foreshortening)
    m3, m4 = mech.M3 / n3, rocker.mass_per_length * mech.lengths[3] / n4
    ma3, ma4 = m3 * a3, m4 * a4
    A = mech.L2 * np.array([math.cos(theta2), math.sin(theta2)])
    O4 = np.array([mech.lengths[0], 0.0])

    def balance(lhs, rhs, sizes, tol=1e-12):
        """lhs = rhs to tol of the sum of the sizes of the terms."""
        assert np.abs(np.asarray(lhs) - np.asarray(rhs)).max() <= tol * sum(sizes)

    def size(arms, forces):
        """The moments' sizes |arm| |force| of forces (k, 2) at arms (k, 2)."""
        return np.sum(np.linalg.norm(arms, axis=-1) * np.linalg.norm(forces, axis=-1))

    norm = np.linalg.norm
    F23, F43, F34, F14, F12 = (g[k] for k in ("F23", "F43", "F34", "F14", "F12"))
    balance(F43 + F34, 0.0, [norm(F43), norm(F34)])
    balance(ma3.sum(0), F23 + F43, [np.abs(ma3).sum(), norm(F23), norm(F43)])
    balance(ma4.sum(0), F14 + F34, [np.abs(ma4).sum(), norm(F14), norm(F34)])
    balance(cross(r3 - A, ma3).sum(), cross(B - A, F43), [size(r3 - A, ma3), size(B - A, F43)])
    balance(cross(r4 - O4, ma4).sum(), cross(B - O4, F34), [size(r4 - O4, ma4), size(B - O4, F34)])
    ma = np.vstack([ma3, ma4])
    balance(F12 + F14, ma.sum(0), [norm(F12), norm(F14), np.abs(ma).sum()])
    r = np.vstack([r3, r4])
    balance(
        jf.torque + cross(O4, F14),
        cross(r, ma).sum(),
        [abs(jf.torque), size(O4, F14), size(r, ma)],
    )
    for first, F_first, rr, mma, FB, q, K, EI in (
        (A, F23, r3, ma3, F43, v, difference_matrix(n3, mech.L3), mech.EI),
        (O4, F14, r4, ma4, F34, w, difference_matrix(n4, mech.lengths[3]), rocker.EI),
    ):
        elastic = EI * (K @ q)
        for i in range(q.size):
            ri = rr[i]
            near = cross(ri - first, F_first) - cross(ri - rr[: i + 1], mma[: i + 1]).sum()
            far = cross(ri - B, FB) - cross(ri - rr[i + 1 :], mma[i + 1 :]).sum()
            sizes = [size(ri - first, F_first), size(ri - B, FB), size(ri - rr, mma)]
            balance(near, elastic[i], sizes)
            balance(-far, elastic[i], sizes)


# 5. The crank's power --------------------------------------------------------------------


def elastic_energy(n, L, EI, q):
    """The lumped elastic energy of a link, 1/2 EI sum W_i (K q)_i^2 (W the tributary
    lengths, K the difference matrix 2.82; ``four_bar_elastic.rest_energy``'s) [J]."""
    return 0.5 * EI * fbe.tributary_lengths(n, L) @ (difference_matrix(n, L) @ q) ** 2


def energy(mech, rocker, theta2, s, foreshortening):
    """Kinetic energy of both links' masses (``velocities``) plus both links' elastic
    energies [J]."""
    v, _, w, _ = s
    v3, v4, _ = fef.velocities(mech, rocker, theta2, *s, foreshortening)
    L4, n3, n4 = mech.lengths[3], mech.n_masses, rocker.n_masses
    T3 = 0.5 * mech.M3 / n3 * np.sum(v3 * v3)
    T4 = 0.5 * rocker.mass_per_length * L4 / n4 * np.sum(v4 * v4)
    U3 = elastic_energy(n3, mech.L3, mech.EI, v)
    U4 = elastic_energy(n4, L4, rocker.EI, w)
    return T3 + T4 + U3 + U4


def remainder(n, L, q, qd, forces, e, j, foreshortening):
    """The power P_r a link's geometry leaves over (derived in the test below): forces
    (n + 1, 2) the global forces at its masses and at B, e, j its chord frame's axes."""
    h, s = slopes(n, L, q)
    _, sd = slopes(n, L, qd)
    R = np.cumsum(forces[::-1], axis=0)[::-1]  # R_k: the force across segment k
    if foreshortening:
        return 0.5 * np.sum(h * s * s * sd * (R @ j))
    return np.sum(h * s * sd * (R @ e))


@pytest.mark.parametrize("geometry, branch", CASES)
@pytest.mark.parametrize("foreshortening", [True, False])
def test_the_crank_power_is_the_rate_of_the_energy_and_the_links_remainder(
    geometry, branch, foreshortening
):
    """T omega2 = d/dt (T3 + T4 + U3 + U4) + P_r3 + P_r4, with P_r derived here.

    Each link is a massless beam carrying the forces G_0 at its first pin (F23 at A, F14
    at O4), G_j = -m a_j at its mass j (the D'Alembert forces) and G_{n+1} at B (F43,
    F34); they sum to zero with zero moment (test 4), so their power sum G_k . dr_k/dt is
    the same in every rigidly moving frame. In the global frame, summed over both links,
    it is F23 . v_A + (F43 + F34) . v_B - sum m a . v = T omega2 - d(T3 + T4)/dt: O4 does
    not move, F34 = -F43 at the massless pin B (which both links reach: the loop closes),
    and the massless crank's torque is T = (A x F23)_z, so T omega2 = F23 . v_A. In a
    link's chord frame (its first pin fixed), with the segments l_k = r_k - r_{k-1} and
    R_k = sum_{j >= k} G_j the force across segment k, it is sum_k R_k . dl_k/dt, and the
    cut moments obey M_k - M_{k-1} = -(l_k x R_k)_z (M_0 = M_{n+1} = 0). With EI (K q)_i =
    M_i and (K q)_i = (s_{i+1} - s_i)/W_i (the three-point formula 2.82, W_i the
    tributary lengths), summing by parts gives dU/dt + P_r, U = 1/2 EI sum W_i (K q)_i^2,
    and:

    - thesis model, l_k = h_k (1, s_k): P_r = sum_k h_k s_k (ds_k/dt) R_k . i, the axial
      force's power on the segments' stretch (second order in s);
    - foreshortening model, l_k = h_k (1 - s_k^2/2, s_k): P_r = 1/2 sum_k h_k s_k^2
      (ds_k/dt) R_k . j, what is left of it (fourth order: the segments stretch as
      h sqrt(1 + s^4/4)).

    So the balance holds with P_r for each link, in its own chord frame (the rigid
    rocker's ``tests/test_four_bar_foreshortening_reference.py`` has the coupler's alone).

    d/dt (T3 + T4 + U3 + U4) by central differences along q0 + qd0 t + qdd0 t^2/2 for both
    links (its derivative at t = 0 is the solved motion's) at omega2 tau = 4e-5 and 2e-5:
    the gap to T omega2 - P_r falls as tau^2 (observed order 1.9999 ... 2.0001, asserted
    in [1.9, 2.1]; the gap below 1e-5 of the scale |T omega2| + |dU/dt|, measured up to
    2.9e-6) and Richardson's extrapolation meets it to 1e-9 of the scale (measured up to
    2.0e-11; rounding 1e-16 E / tau ~ 1e-11 W). Each link's P_r is needed: it is 100 times
    that bound or more (measured |P_r| over the scale: coupler 2.8e-6 ... 9.4e-5, rocker
    4.4e-7 ... 3.7e-4 for the foreshortening model; coupler 1.2e-5 ... 9.6e-3, rocker
    2.4e-4 ... 1.5e-2 for the thesis model)."""
    mech, rocker = four_bar(geometry, branch)
    n3, n4, L3, L4, w2 = mech.n_masses, rocker.n_masses, mech.L3, mech.lengths[3], mech.omega2
    rng = np.random.default_rng(5 + len(geometry) + len(branch))
    for theta2 in rng.uniform(0, 2 * math.pi, 2):
        s0 = state(mech, rng)
        v, vd, w, wd = s0
        vdd, wdd = fef.accelerations(mech, rocker, theta2, *s0, foreshortening)
        jf = fef.joint_forces(mech, rocker, theta2, *s0, vdd, wdd, foreshortening)
        g = jf.global_components()
        a3, a4, _ = fef.global_accelerations(mech, rocker, theta2, *s0, vdd, wdd, foreshortening)
        c = fef.chords(mech, rocker, theta2, *s0, vdd, wdd, foreshortening)
        power = jf.torque * w2
        K3, K4 = difference_matrix(n3, L3), difference_matrix(n4, L4)
        W3, W4 = fbe.tributary_lengths(n3, L3), fbe.tributary_lengths(n4, L4)
        dU = mech.EI * W3 @ ((K3 @ v) * (K3 @ vd)) + rocker.EI * W4 @ ((K4 @ w) * (K4 @ wd))
        m3, m4 = mech.M3 / n3, rocker.mass_per_length * L4 / n4
        P3 = remainder(n3, L3, v, vd, np.vstack([-m3 * a3, g["F43"]]), c.e3, c.j3, foreshortening)
        P4 = remainder(n4, L4, w, wd, np.vstack([-m4 * a4, g["F34"]]), c.e4, c.j4, foreshortening)
        rates = []
        for tau in np.array([4e-5, 2e-5]) / w2:
            E = []
            for t in (tau, -tau):
                st_ = (
                    v + vd * t + vdd * t * t / 2,
                    vd + vdd * t,
                    w + wd * t + wdd * t * t / 2,
                    wd + wdd * t,
                )
                E.append(energy(mech, rocker, theta2 + w2 * t, st_, foreshortening))
            rates.append((E[0] - E[1]) / (2 * tau))
        scale = abs(power) + abs(dU)
        coarse, fine = (abs(power - dE - P3 - P4) for dE in rates)
        richardson = (4 * rates[1] - rates[0]) / 3
        assert coarse <= 1e-5 * scale, coarse / scale
        assert 1.9 <= math.log2(coarse / fine) <= 2.1, math.log2(coarse / fine)
        assert abs(power - richardson - P3 - P4) <= 1e-9 * scale
        assert min(abs(P3), abs(P4)) >= 100 * 1e-9 * scale, (P3 / scale, P4 / scale)


@pytest.mark.parametrize("foreshortening", [True, False])
def test_the_power_balance_holds_along_an_integrated_trajectory(foreshortening):
    """The same balance integrated in time: from a vibrating state, scipy's DOP853 (rtol
    1e-11) on ``first_order_rhs`` over a tenth of a revolution, E(t) - E(0) = int_0^t
    (T omega2 - P_r3 - P_r4) dt', the integral by the trapezoidal rule on 64 and 128
    intervals: its error falls by 4 (observed order 2.003 and 2.002, asserted in [1.8,
    2.2]) and Richardson's extrapolation meets E(t) - E(0) to 1e-6 of the energy
    exchanged, int |T omega2| dt (measured 8.9e-8 and 4.8e-8 with and without
    foreshortening: the integrator's tolerance and the trapezoid's next term). The
    thesis model's remainders are needed: their integral is 1.9e-3 of the energy
    exchanged, asserted above 100 times the bound. The foreshortening model's are of
    fourth order in the slopes and here integrate to 3.5e-6 only (their magnitude's
    integral 6.9e-5), so without them its balance would close to 4e-6: this test
    checks its first_order_rhs and the energy's consistency, the remainder itself test 5."""
    mech = FourBar(n_masses=3, rocker_n_masses=2)
    rocker = fef.rocker_of(mech)
    n3, n4, L3, L4, w2 = 3, 2, mech.L3, mech.lengths[3], mech.omega2
    v, vd, w, wd = state(mech, np.random.default_rng(2))
    t_end = 0.2 * math.pi / w2
    t = np.linspace(0.0, t_end, 129)
    sol = solve_ivp(
        fef.first_order_rhs(mech, rocker, foreshortening, theta2_start=0.4),
        (0.0, t_end),
        np.concatenate([v, w, vd, wd]),
        method="DOP853",
        t_eval=t,
        rtol=1e-11,
        atol=1e-13,
    )
    assert sol.success
    E, net = [], []
    m3, m4 = mech.M3 / n3, rocker.mass_per_length * L4 / n4
    for tk, y in zip(t, sol.y.T):
        s = (y[:n3], y[n3 + n4 : 2 * n3 + n4], y[n3 : n3 + n4], y[2 * n3 + n4 :])
        theta2 = 0.4 + w2 * tk
        rates = fef.accelerations(mech, rocker, theta2, *s, foreshortening)
        jf = fef.joint_forces(mech, rocker, theta2, *s, *rates, foreshortening)
        g = jf.global_components()
        a3, a4, _ = fef.global_accelerations(mech, rocker, theta2, *s, *rates, foreshortening)
        c = fef.chords(mech, rocker, theta2, *s, *rates, foreshortening)
        G3, G4 = np.vstack([-m3 * a3, g["F43"]]), np.vstack([-m4 * a4, g["F34"]])
        P3 = remainder(n3, L3, s[0], s[1], G3, c.e3, c.j3, foreshortening)
        P4 = remainder(n4, L4, s[2], s[3], G4, c.e4, c.j4, foreshortening)
        E.append(energy(mech, rocker, theta2, s, foreshortening))
        net.append((jf.torque * w2, P3 + P4))
    E, net = np.array(E), np.array(net)

    def trapezoid(f, stride):
        """The trapezoidal integral of f from 0 to t_end on every stride-th sample."""
        g, dt = f[::stride], t[stride] - t[0]
        return dt * (0.5 * (g[0] + g[-1]) + g[1:-1].sum())

    exchanged = trapezoid(np.abs(net[:, 0]), 1)
    coarse, fine = (trapezoid(net[:, 0] - net[:, 1], k) for k in (2, 1))
    change = E[-1] - E[0]
    assert 1.8 <= math.log2(abs(coarse - change) / abs(fine - change)) <= 2.2
    assert abs((4 * fine - coarse) / 3 - change) <= 1e-6 * exchanged
    if not foreshortening:
        assert abs(trapezoid(net[:, 1], 1)) >= 100 * 1e-6 * exchanged


# 6. The stiff rocker ---------------------------------------------------------------------


def quasi_static_rocker(mech, rocker, kin, F43):
    """The rocker's deflection under the loads it carries as a rigid body in the
    rigid-rocker foreshortening reference: its lumped masses' D'Alembert forces (rigid
    rotation about O4 at that model's omega4, alpha4) and -F43 at B (``kin`` and F43 in the
    coupler frame of ``foreshortening.kinematics`` / ``residual``). Its bending moment
    (2.78 from O4) over EI4, through the difference matrix."""
    n4, L4 = rocker.n_masses, mech.lengths[3]
    m = rocker.mass_per_length * L4 / n4
    xi = fbe.stations(n4, L4)
    om4, al4 = kin["omega4"][0], kin["alpha4"][0]
    e3 = np.array([kin["cos3"][0], kin["sin3"][0]])
    e4 = np.array([kin["cos4"][0], kin["sin4"][0]])
    P = F43[0] * e3 + F43[1] * perp(e3)
    Ex, Ey = m * om4**2 * xi, -m * al4 * xi
    F34 = -np.array([P @ e4, P @ perp(e4)])
    F14 = -F34 - np.array([Ex.sum(), Ey.sum()])
    M = np.array([F14[1] * xi[j] + np.sum((xi[j] - xi[: j + 1]) * Ey[: j + 1]) for j in range(n4)])
    return np.linalg.solve(difference_matrix(n4, L4), M) / rocker.EI


@pytest.mark.parametrize("branch", ["open", "crossed"])
@pytest.mark.parametrize("theta2", [0.7, 3.0])
def test_a_stiff_rocker_gives_the_rigid_rocker_foreshortening_reference(theta2, branch):
    """E4 x 1e2, 1e4, 1e6, the rocker's mass unchanged: the coupler's accelerations and
    its joint forces at A and B (its chord frame) tend to those of
    ``foreshortening.accelerations`` / ``residual`` for the FourBar with a rigid rocker of
    the same mass and inertia about O4 (``rigid_equivalent``), like 1/E4.

    The coupler vibrates (``vibrating``); the rocker's state is its quasi-static
    deflection under that reference's loads (``quasi_static_rocker``, ~ 1/E4) at rest
    relative to it (at w = 0 the lumped rocker carries no moment whatever E4, and its
    masses would move as a hinged chain: the limit is singular there, as for the thesis
    model in ``tests/test_four_bar_elastic_reference.py``). Its chord's shortening, ~
    w^2 ~ 1/E4^2, drops out faster. Measured (theta2 = 0.7, open): accelerations 6.42e-6,
    6.41e-8, 6.41e-10 of their largest, forces 1.40e-4, 1.40e-6, 1.40e-8 of theirs; rates
    per decade of E4 0.9999 ... 1.0005 over the four cases (asserted within 0.01 of 1).
    The rigid rocker's reference solves the coupler alone (its rocker's moment balance as
    a condition on F43), so this checks this module's coupling at B and its rocker's
    loop terms against an independent route."""
    n3, n4 = 5, 4
    base = FourBar(n_masses=n3, rocker_n_masses=n4, branch=branch)
    rigid = rigid_equivalent(base)
    assert rigid.I4 == pytest.approx(base.I4, rel=1e-14)  # the lumped rocker's sum m x^2
    rng = np.random.default_rng(1)
    v, vd = vibrating(base, rng)
    vdd_ref = fs.accelerations(rigid, theta2, v, vd)
    _, f_ref = fs.residual(rigid, theta2, v, vd, vdd_ref[:, None], forces=True)
    f_ref = np.array([q[0] for q in f_ref])  # F23x, F23y, F43x, F43y, coupler frame
    kin = fs.kinematics(rigid, theta2, v[:, None], vd[:, None], vdd_ref[:, None])
    da, df = [], []
    for stiffer in (1e2, 1e4, 1e6):
        mech = base.replace(rocker_E=base.E * stiffer)
        rocker = fef.rocker_of(mech)
        w, wd = quasi_static_rocker(mech, rocker, kin, f_ref[2:]), np.zeros(n4)
        vdd, wdd = fef.accelerations(mech, rocker, theta2, v, vd, w, wd)
        jf = fef.joint_forces(mech, rocker, theta2, v, vd, w, wd, vdd, wdd)
        da.append(np.abs(vdd - vdd_ref).max() / np.abs(vdd_ref).max())
        df.append(np.abs(np.concatenate([jf.F23, jf.F43]) - f_ref).max() / np.abs(f_ref).max())
    for d in (da, df):
        rates = np.log10(np.array(d[:-1]) / np.array(d[1:])) / 2.0  # per decade of E4
        assert rates == pytest.approx([1.0, 1.0], abs=0.01)
    assert da[-1] < 1e-8 and df[-1] < 1e-7


# The refusals ----------------------------------------------------------------------------


def test_it_refuses_a_rigid_link_damping_and_a_rocker_not_the_four_bars():
    z = np.zeros(3)
    for mech in (FourBar(n_masses=3), FourBar(n_masses=0, rocker_n_masses=3)):
        with pytest.raises(ParameterError, match="both elastic"):
            fef.accelerations(mech, fbe.ElasticRocker(n_masses=3), 0.0, z, z, z, z)
    mech = FourBar(n_masses=3, rocker_n_masses=3, rayleigh_alpha=1.0)
    with pytest.raises(ParameterError, match="no damping"):
        fef.accelerations(mech, fef.rocker_of(mech), 0.0, z, z, z, z)
    mech = FourBar(n_masses=3, rocker_n_masses=3)
    with pytest.raises(ParameterError, match="not the FourBar's own"):
        fef.accelerations(mech, fbe.ElasticRocker(n_masses=3, E=1e11), 0.0, z, z, z, z)
    with pytest.raises(ParameterError, match="shape"):
        fef.accelerations(mech, fef.rocker_of(mech), 0.0, z, z, z[:2], z[:2])
