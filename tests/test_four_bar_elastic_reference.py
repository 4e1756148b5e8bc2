"""The dense reference of the four-bar with an elastic coupler AND an elastic rocker
(``flexmech.verification.four_bar_elastic``; derivation: ``docs/elastic_rocker.md``).

Checked against what it must reduce to or obey: its chords against the rigid-rocker
reference's kinematics; the rigid-rocker reference (``verification.reference``) as the
rocker's E grows; the pinned-pinned Euler-Bernoulli beam for each link at rest; the
conservation of the lumped energy at rest; and, on random states, the balances of each
link and of the whole linkage written in the global frame with the masses' accelerations
taken by finite differences of their positions (not from the frames' formulas).
"""

import math

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st
from scipy.integrate import solve_ivp
from scipy.linalg import eigh

from flexmech.errors import ParameterError
from flexmech.model.four_bar import FourBar
from flexmech.verification import four_bar_elastic as fbe
from flexmech.verification import reference


def cross(a, b):
    """z-component of a x b for plane vectors (arrays of shape (..., 2))."""
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


def wrap(x):
    """An angle difference into [-pi, pi)."""
    return (x + math.pi) % (2 * math.pi) - math.pi


@pytest.mark.parametrize("branch", ["open", "crossed"])
@pytest.mark.parametrize("theta2", [0.0, 1.0, 2.5, 4.0, 5.5])
def test_the_chords_move_as_the_rigid_four_bar_of_the_reference(branch, theta2):
    # The rigid-rocker reference's own steps (circle intersection, 2x2 solves) against
    # this module's closed forms (R1)-(R3): equal to rounding.
    mech = FourBar(branch=branch)
    c = fbe.chords(mech, theta2)
    th3, om3, th4, om4, al3, al4 = reference._four_bar_solution(mech, theta2)
    assert wrap(c.theta3 - th3) == pytest.approx(0.0, abs=1e-13)
    assert wrap(c.theta4 - th4) == pytest.approx(0.0, abs=1e-13)
    w = mech.omega2
    assert [c.omega3, c.omega4] == pytest.approx([om3, om4], abs=1e-12 * w)
    assert [c.alpha3, c.alpha4] == pytest.approx([al3, al4], abs=1e-12 * w * w)
    assert np.allclose(c.B, c.O4 + mech.lengths[3] * c.e4, atol=1e-15)  # the loop closes


def quasi_static_rocker(mech, rocker, theta2, F43):
    """The rocker's deflection under the loads it carries as a rigid body: the rigid
    rocker's lumped D'Alembert forces (w = 0, no deflection acceleration) and -F43 at B,
    F43 the rigid-rocker reference's force on the coupler (coupler frame). Its bending
    moment (2.78 on the rocker, from O4) over EI4, through the difference matrix."""
    c = fbe.chords(mech, theta2)
    n4, L4 = rocker.n_masses, mech.lengths[3]
    m = rocker.mass_per_length * L4 / n4
    xi = fbe.stations(n4, L4)
    Ex, Ey = m * c.omega4**2 * xi, -m * c.alpha4 * xi
    P = F43[0] * c.e3 + F43[1] * c.j3
    F34 = -np.array([P @ c.e4, P @ c.j4])
    F14 = -F34 - np.array([Ex.sum(), Ey.sum()])
    M = np.array([F14[1] * xi[j] + np.sum((xi[j] - xi[: j + 1]) * Ey[: j + 1]) for j in range(n4)])
    return np.linalg.solve(reference.difference_matrix(n4, L4), M) / rocker.EI


@pytest.mark.parametrize("linear", [False, True])
@pytest.mark.parametrize("theta2", [0.7, 3.0])
def test_a_stiff_rocker_gives_the_rigid_rocker_four_bar(theta2, linear):
    """E4 x 1e2, 1e4, 1e6: the coupler's accelerations and the joint forces at A and B
    tend to the rigid-rocker reference's with I4 = sum m4 xi_j^2 = M4 L4^2 (1 - 1/(4 n4^2))/3
    (the lumped rocker's inertia about O4), like 1/E4.

    The state of the rocker is its quasi-static deflection (``quasi_static_rocker``,
    proportional to 1/E4) at rest relative to it: at w = 0 the rocker carries no moment
    whatever E4, and its masses would move as a hinged chain (the limit is singular
    there; docs/elastic_rocker.md). Measured (theta2 = 0.7, nonlinear): coupler
    accelerations 7.81e-6, 7.81e-8, 7.81e-10 of their largest, joint forces 2.22e-4,
    2.22e-6, 2.22e-8 of theirs: a rate of 1.000 in E4. Linearised: the coupler's
    accelerations equal the reference's to rounding at any E4 (in this model the rocker
    acts on the linearised coupler through the rigid axial force alone), the forces
    differ like 1/E4 (1.69e-5, 1.69e-7, 1.69e-9)."""
    n3, n4 = 5, 4
    mech = FourBar(n_masses=n3)
    L4 = mech.lengths[3]
    M4 = fbe.ElasticRocker().resolve(mech).mass_per_length * L4
    I4 = M4 * L4**2 * (1 - 1 / (4 * n4**2)) / 3  # = sum m x^2 at x = (2j - 1) L4/(2 n4)
    assert I4 == pytest.approx(
        np.sum(M4 / n4 * fbe.stations(n4, L4) ** 2), rel=1e-14
    )  # the closed form
    rigid = FourBar(n_masses=n3, mass_ratio=M4 / mech.M3, rocker_inertia_ratio=I4 / (M4 * L4**2))
    rng = np.random.default_rng(1)
    v, vd = 1e-3 * rng.standard_normal(n3), 0.3 * rng.standard_normal(n3)
    vdd_ref, f_ref = reference.accelerations(rigid, theta2, v, vd, linear=linear)
    f_ref = np.array(f_ref)  # F23x, F23y, F43x, F43y, coupler frame
    da, df = [], []
    for stiffer in (1e2, 1e4, 1e6):
        rocker = fbe.ElasticRocker(n_masses=n4, E=mech.E * stiffer).resolve(mech)
        w, wd = quasi_static_rocker(mech, rocker, theta2, f_ref[2:]), np.zeros(n4)
        vdd, wdd = fbe.accelerations(mech, rocker, theta2, v, vd, w, wd, linear=linear)
        jf = fbe.joint_forces(mech, rocker, theta2, v, vd, w, wd, vdd, wdd, linear=linear)
        da.append(np.abs(vdd - vdd_ref).max() / np.abs(vdd_ref).max())
        df.append(np.abs(np.concatenate([jf.F23, jf.F43]) - f_ref).max() / np.abs(f_ref).max())
    rates = np.log10(np.array(df[:-1]) / np.array(df[1:])) / 2.0  # per decade of E4
    assert rates == pytest.approx([1.0, 1.0], abs=0.01)
    assert df[-1] < 1e-7
    if linear:
        assert max(da) < 1e-13
    else:
        assert np.log10(da[0] / da[1]) / 2 == pytest.approx(1.0, abs=0.01)
        assert np.log10(da[1] / da[2]) / 2 == pytest.approx(1.0, abs=0.01)
        assert da[-1] < 1e-8


def rest_frequencies(n3, n4):
    """The natural frequencies [rad/s] of each link, the linkage held at rest (theta2 =
    1.1) from ``rest_matrices``, the largest coupling between the links' blocks of the
    stiffness matrix, and its asymmetry (both relative to its largest entry)."""
    mech = FourBar(n_masses=n3)
    rocker = fbe.ElasticRocker(n_masses=n4, h=0.003, E=2.0e11).resolve(mech)
    mass, stiff = fbe.rest_matrices(mech, rocker, theta2=1.1)
    scale = np.abs(stiff).max()
    coupling = max(np.abs(stiff[:n3, n3:]).max(), np.abs(stiff[n3:, :n3]).max()) / scale
    asymmetry = np.abs(stiff - stiff.T).max() / scale
    om3 = np.sqrt(eigh(stiff[:n3, :n3], mass[:n3, :n3], eigvals_only=True))
    om4 = np.sqrt(eigh(stiff[n3:, n3:], mass[n3:, n3:], eigvals_only=True))
    return mech, rocker, om3, om4, coupling, asymmetry


def test_at_rest_the_links_vibrate_apart_as_pinned_beams_converging_at_order_two():
    """Crank held (omega2 = 0): A and B stand still, the linearised links decouple, and
    each is the lumped pinned-pinned beam, omega_k = (k pi/L)^2 sqrt(EI/(rho A)).

    The rocker here is stiffer than the coupler (h4 = 3 mm, E4 = 200 GPa). Measured
    relative errors of omega_1 at n = 8, 16, 32: 1.043e-2, 2.909e-3, 7.653e-4, the same
    for either link (the lumped beam is self-similar); orders 1.84, 1.93, tending to 2
    (model.md Section 4 gives 2.0 for the coupler); omega_2 likewise (4.16e-2, 1.16e-2,
    3.06e-3). The coupler's block equals the rigid-rocker reference's stiffness per mass
    times m3 (``reference.stiffness_per_mass``), and the stiffness matrix is symmetric
    (reciprocity) to rounding."""
    errors3, errors4 = [], []
    for n in (8, 16, 32):
        mech, rocker, _, om4, coupling, asymmetry = rest_frequencies(2, n)
        assert coupling < 1e-14 and asymmetry < 1e-13
        L4 = mech.lengths[3]
        exact4 = (np.arange(1, 3) * np.pi / L4) ** 2 * math.sqrt(rocker.EI / rocker.mass_per_length)
        errors4.append(1.0 - om4[:2] / exact4)
        mech, rocker, om3, _, coupling, asymmetry = rest_frequencies(n, 2)
        assert coupling < 1e-14 and asymmetry < 1e-13
        exact3 = (np.arange(1, 3) * np.pi / mech.L3) ** 2 * math.sqrt(mech.EI / (mech.rho * mech.A))
        errors3.append(1.0 - om3[:2] / exact3)
        if n == 8:
            _, stiff = fbe.rest_matrices(mech, rocker, theta2=1.1)
            S = reference.stiffness_per_mass(mech)
            assert np.abs(stiff[:n, :n] / (mech.M3 / n) - S).max() < 1e-13 * np.abs(S).max()
    for errors in (np.array(errors3), np.array(errors4)):
        assert np.all(errors > 0)  # the lumped beam is softer, from below
        assert errors[:, 0] == pytest.approx([1.043e-2, 2.909e-3, 7.653e-4], rel=1e-3)
        orders = np.log2(errors[:-1] / errors[1:])
        assert np.all((orders > 1.8) & (orders < 2.05))
        assert np.all(orders[1] > orders[0])  # towards 2


def test_at_rest_the_linearised_linkage_conserves_its_lumped_energy():
    """omega2 = 0, no damping, both links deflected (the coupler in its first two
    half-sines, the rocker in its first), from rest: T + U of (R15), defined from the
    difference matrix and the node spacings alone, stays at its start to the integrator's
    tolerance (DOP853, rtol 1e-11): measured 4.0e-12 relative over 0.05 s (24 periods of
    the coupler's first mode, n3 = 3, n4 = 2), at amplitudes 1e-4 and 1e-2 m.

    The nonlinear model does not conserve it (0.0016 at 1e-4 m, 0.0167 at 1e-3 m, 0.24
    at 1e-2 m): its moments keep the axial force times the deflection (2.78) but, with
    the chords at constant length, not the axial force's work on the links'
    foreshortening (model.md Section 10), and at rest the axial forces are set by the
    links' own shears. The drift is of relative order one in the amplitude (ratio 10.3
    per decade): it is the second-order terms, and it vanishes with them."""
    n3, n4 = 3, 2
    mech = FourBar(n_masses=n3)
    rocker = fbe.ElasticRocker(n_masses=n4).resolve(mech)
    x, xi = fbe.stations(n3, mech.L3), fbe.stations(n4, mech.lengths[3])

    def drift(amp, nonlinear):
        """Largest relative change of T + U from a deflection of size amp [m]."""
        v0 = amp * (np.sin(np.pi * x / mech.L3) + 0.3 * np.sin(2 * np.pi * x / mech.L3))
        w0 = -amp * np.sin(np.pi * xi / mech.lengths[3])
        y0 = np.concatenate([v0, w0, np.zeros(n3 + n4)])
        f = fbe.first_order_rhs(mech, rocker, nonlinear=nonlinear, omega2=0.0, theta2_start=0.8)
        sol = solve_ivp(f, (0.0, 0.05), y0, method="DOP853", rtol=1e-11, atol=1e-11 * amp)
        assert sol.success
        energy = np.array([fbe.rest_energy(mech, rocker, y) for y in sol.y.T])
        return np.abs(energy / energy[0] - 1.0).max()

    assert drift(1e-2, nonlinear=False) < 2e-11
    assert drift(1e-4, nonlinear=False) < 2e-11
    small, large = drift(1e-4, nonlinear=True), drift(1e-3, nonlinear=True)
    assert 1e-3 < small < large and large / small == pytest.approx(10.0, rel=0.1)


def global_accelerations(mech, rocker, theta2, omega2, v, vd, vdd, w, wd, wdd, h):
    """The masses' accelerations in the global frame [m/s^2]: seven-point (sixth-order)
    second differences in time of their positions (R4) along theta2 + omega2 t and the
    deflections' Taylor polynomials. With omega2 h = 0.02 the truncation, ~ (omega2 h)^6
    of the largest acceleration times binomial factors, and the rounding, ~ 6 eps |r|/h^2,
    are both below 1e-10 of the accelerations."""
    stencil = [(-3, 2.0), (-2, -27.0), (-1, 270.0), (0, -490.0), (1, 270.0), (2, -27.0)]
    stencil.append((3, 2.0))
    a3, a4 = 0.0, 0.0
    for k, c in stencil:
        t = k * h
        r3, r4 = fbe.positions(
            mech,
            rocker,
            theta2 + omega2 * t,
            v + vd * t + 0.5 * vdd * t * t,
            w + wd * t + 0.5 * wdd * t * t,
        )
        a3, a4 = a3 + c * r3, a4 + c * r4
    return a3 / (180 * h * h), a4 / (180 * h * h)


@settings(max_examples=25, deadline=None)
@given(
    theta2=st.floats(0.0, 2 * math.pi),
    omega2=st.floats(20.0, 60.0),
    n3=st.integers(1, 6),
    n4=st.integers(1, 6),
    branch=st.sampled_from(["open", "crossed"]),
    rocker_ratio=st.sampled_from([0.9, 1.1]),
    h4=st.floats(0.0015, 0.004),
    E4=st.floats(2e10, 2e11),
    seed=st.integers(0, 2**32 - 1),
)
def test_the_joint_forces_balance_every_part_of_the_linkage(
    theta2, omega2, n3, n4, branch, rocker_ratio, h4, E4, seed
):
    """On random states of the nonlinear model, written in the global frame with the
    masses' D'Alembert forces -m a from finite differences of their positions (not from
    the frames' acceleration formulas the model uses):

    - Newton's third law at B: F43 (coupler frame) = -F34 (rocker frame);
    - each link's force balance and its moment balance about its first pin;
    - the whole linkage: ground reactions at O2 (through the massless crank) and O4 plus
      every D'Alembert force vanish, and so does their moment about O2 with the driving
      torque;
    - the bending equation of each link cut at each station, its moment now taken from
      the part beyond the cut (towards B), the solve having used the part before it.

    All to 1e-8 of the largest term in the sum (a moment's size taken as |arm| |force|,
    which the differences' error scales with); measured: at most 4e-10 over 300 random
    states (the third law: 4e-16)."""
    mech = FourBar(n_masses=n3, branch=branch, rocker_ratio=rocker_ratio, omega2=omega2)
    rocker = fbe.ElasticRocker(n_masses=n4, h=h4, E=E4).resolve(mech)
    rng = np.random.default_rng(seed)
    v, vd = 3e-3 * rng.standard_normal(n3), rng.standard_normal(n3)
    w, wd = 3e-3 * rng.standard_normal(n4), rng.standard_normal(n4)
    vdd, wdd = fbe.accelerations(mech, rocker, theta2, v, vd, w, wd)
    jf = fbe.joint_forces(mech, rocker, theta2, v, vd, w, wd, vdd, wdd)
    g = jf.global_components()
    c = fbe.chords(mech, theta2)
    r3, r4 = fbe.positions(mech, rocker, theta2, v, w)
    a3, a4 = global_accelerations(
        mech, rocker, theta2, omega2, v, vd, vdd, w, wd, wdd, h=0.02 / omega2
    )
    m3, m4 = mech.M3 / n3, rocker.mass_per_length * mech.lengths[3] / n4
    D3, D4 = -m3 * a3, -m4 * a4

    def forces(F):
        """Forces (k, 2) as a term of ``zero``: their values and sizes."""
        return F, np.linalg.norm(F, axis=-1)

    def moments(arms, F):
        """The moments of forces F (k, 2) at arms (k, 2), and |arm| |F|: the size the
        differences' error scales with, whatever the angle between them."""
        return cross(arms, F), np.linalg.norm(arms, axis=-1) * np.linalg.norm(F, axis=-1)

    def zero(terms, tol=1e-8):
        """The terms, each (values, sizes) over k >= 0 members, add up to zero to tol
        of the largest size."""
        total = sum(values.sum(axis=0) for values, _ in terms)
        scale = max(sizes.max() for _, sizes in terms if sizes.size)
        assert np.abs(total).max() <= tol * scale, (total, scale)

    F43, F34, F23, F14, F12 = (g[k][None, :] for k in ("F43", "F34", "F23", "F14", "F12"))
    A, B, O4 = c.A[None, :], c.B[None, :], c.O4[None, :]
    zero([forces(F43), forces(F34)], tol=1e-14)  # third law
    zero([forces(F23), forces(F43), forces(D3)])  # the coupler's forces
    zero([forces(F14), forces(F34), forces(D4)])  # the rocker's
    zero([moments(B - A, F43), moments(r3 - A, D3)])  # the coupler about A
    zero([moments(B - O4, F34), moments(r4 - O4, D4)])  # the rocker about O4
    zero([forces(F12), forces(F14), forces(D3), forces(D4)])  # the whole linkage
    torque = (np.array([jf.torque]), np.abs([jf.torque]))
    zero([torque, moments(O4, F14), moments(r3, D3), moments(r4, D4)])  # about O2
    # Bending moments from the far side of each cut (sagging positive: the moment on the
    # near part, = that of the far part's forces about the cut).
    for r, D, F_B, K, d, EI in (
        (r3, D3, F43, reference.difference_matrix(n3, mech.L3), v, mech.EI),
        (r4, D4, F34, reference.difference_matrix(n4, mech.lengths[3]), w, rocker.EI),
    ):
        elastic = EI * (K @ d)
        for i in range(len(d)):
            far = [moments(r[i + 1 :] - r[i], D[i + 1 :]), moments(B - r[i], F_B)]
            zero([*far, (-elastic[i : i + 1], np.abs(elastic[i : i + 1]))])


@settings(max_examples=10, deadline=None)
@given(theta2=st.floats(0.0, 2 * math.pi), seed=st.integers(0, 2**32 - 1))
@example(theta2=0.75, seed=0)
def test_the_linearised_variant_drops_only_second_order_terms(theta2, seed):
    """The nonlinear and the linearised accelerations differ by products of deflections
    (with deflections, their rates, their accelerations). Scaling the motion by s, the
    deflections and their rates by s and the rigid loads with them (omega2 by sqrt(s)),
    from s = 1e-4 to 1e-5, divides the accelerations by 10 and the difference by 100:
    measured orders 1.9999-2.0004 over 40 states (this test's body on theta2 and seed drawn
    by numpy's default_rng(2)), 2.0041 on the slowest one found (the example below).
    The next term is of order s^2.5 (omega2 ~ sqrt(s) in the Coriolis terms), so the
    measured order approaches 2 like sqrt(s): on that state (theta2 = 0.75, seed 0) it is
    2.039 from s = 0.01 and 2.013 from s = 0.001, which is why the scales are this small
    (the difference is still 1e5 times its rounding).

    At a fixed crank speed it would be of order one only (measured 0.94-1.04): the
    deflection accelerations have a part forced by the rigid loads, of order one, and the
    linearised variant drops its product with the deflections too (through the axial
    force, as ``reference`` does for the coupler; docs/elastic_rocker.md)."""
    n3, n4 = 4, 3
    mech = FourBar(n_masses=n3)
    rocker = fbe.ElasticRocker(n_masses=n4, E=1.0e11)
    rng = np.random.default_rng(seed)
    state = [1e-3 * rng.standard_normal(n3), 0.5 * rng.standard_normal(n3)]
    state += [1e-3 * rng.standard_normal(n4), 0.5 * rng.standard_normal(n4)]
    diffs, sizes = [], []
    for s in (1e-4, 1e-5):
        scaled, w2 = [s * a for a in state], mech.omega2 * math.sqrt(s)
        full = np.concatenate(fbe.accelerations(mech, rocker, theta2, *scaled, omega2=w2))
        lin = fbe.accelerations(mech, rocker, theta2, *scaled, linear=True, omega2=w2)
        diffs.append(np.abs(full - np.concatenate(lin)).max())
        sizes.append(np.abs(full).max())
    assert np.log10(sizes[0] / sizes[1]) == pytest.approx(1.0, abs=0.01)
    assert np.log10(diffs[0] / diffs[1]) == pytest.approx(2.0, abs=0.02)


def test_the_links_meet_through_their_axial_forces_only():
    """Each link's transverse force at B is fixed by its own moment balance (R9); what
    the other link sets is its axial force (R11), which acts only times a deflection.
    So the linearised links move independently of each other at any crank speed (their
    axial forces at the rigid-body value), and the nonlinear ones do not: changing the
    rocker's state leaves the linearised coupler's accelerations as they were (to
    rounding, 3e-15), and moves the nonlinear coupler's (measured 7.7e-2 of their largest;
    the rocker's 1.3e-2 by a change of the coupler's)."""
    n3, n4 = 5, 4
    mech = FourBar(n_masses=n3)
    rocker = fbe.ElasticRocker(n_masses=n4)
    rng = np.random.default_rng(7)
    v, vd = 1e-3 * rng.standard_normal(n3), 0.3 * rng.standard_normal(n3)
    w, wd = 1e-3 * rng.standard_normal(n4), 0.3 * rng.standard_normal(n4)
    for linear, (low, high) in ((True, (0.0, 1e-13)), (False, (1e-3, 1.0))):
        vdd, wdd = fbe.accelerations(mech, rocker, 2.0, v, vd, w, wd, linear=linear)
        vdd2, _ = fbe.accelerations(mech, rocker, 2.0, v, vd, -w, 2 * wd, linear=linear)
        _, wdd2 = fbe.accelerations(mech, rocker, 2.0, -v, 2 * vd, w, wd, linear=linear)
        for a, b in ((vdd, vdd2), (wdd, wdd2)):
            assert low <= np.abs(a - b).max() / np.abs(a).max() <= high


def test_a_rocker_field_left_none_is_the_couplers_and_a_bad_one_is_refused():
    mech = FourBar(n_masses=5, E=7e10, h=0.003)
    rocker = fbe.ElasticRocker(b=0.02).resolve(mech)
    assert (rocker.n_masses, rocker.E, rocker.rho, rocker.b, rocker.h) == (
        5,
        7e10,
        2770.0,
        0.02,
        0.003,
    )
    with pytest.raises(ParameterError, match="E = -1"):
        fbe.ElasticRocker(E=-1.0)
    with pytest.raises(ParameterError, match="not set"):
        _ = fbe.ElasticRocker().EI
    with pytest.raises(ParameterError, match="no damping"):
        fbe.accelerations(FourBar(rayleigh_alpha=1.0), fbe.ElasticRocker(), 0.0, *[np.zeros(9)] * 4)
