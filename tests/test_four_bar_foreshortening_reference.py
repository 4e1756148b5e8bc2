"""The foreshortening model of the four-bar's elastic coupler, rigid rocker
(``flexmech.verification.foreshortening`` with a ``FourBar``): a dense reference, checked
here against what it must obey, not against the kernels.

- without foreshortening it is the thesis model of ``verification.reference`` (its own
  circle intersection, 2x2 solves and the rocker's moment balance);
- B closes the loop with the shortened chord c and the rocker, and the masses lie on the
  inextensible segments the model assumes;
- its rates and accelerations are the time derivatives of its positions (central
  differences along a prescribed motion, at second order);
- the solved motion satisfies the rocker's and the coupler's balances, and the bending
  equation with the moment taken from either side of each cut;
- the crank's power is the rate of the kinetic and elastic energy, up to the power that
  each model's link geometry leaves over (derived in ``test_the_crank_power_...``).
"""

import math

import numpy as np
import pytest

from flexmech.model.four_bar import BRANCHES, FourBar
from flexmech.model.lumped import pinned_beam_frequencies, stations
from flexmech.verification import foreshortening as fs
from flexmech.verification import reference

#: Crank-rockers and a double-crank (Grashof, away from their toggles; ``FourBar``
#: validates them), with different masses, rocker inertias and speeds.
GEOMETRIES = {
    "crank-rocker": dict(n_masses=9),
    "crank-rocker, long rocker": dict(
        n_masses=7,
        length_ratio=0.4,
        ground_ratio=1.5,
        rocker_ratio=1.1,
        mass_ratio=0.8,
        rocker_inertia_ratio=0.6,
        omega2=80.0,
    ),
    "double-crank": dict(
        n_masses=5,
        length_ratio=0.6,
        ground_ratio=0.3,
        rocker_ratio=0.8,
        mass_ratio=0.4,
        omega2=40.0,
    ),
}

CASES = [(g, b) for g in GEOMETRIES for b in sorted(BRANCHES)]


def four_bar(geometry, branch):
    """The case of ``GEOMETRIES`` on the given branch; its Grashof class as named."""
    mech = FourBar(branch=branch, **GEOMETRIES[geometry])
    assert mech.grashof == geometry.split(",")[0]
    return mech


def cross(a, b):
    """z-component of a x b for plane vectors (arrays of shape (..., 2))."""
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


def perp(a):
    """a turned +90 degrees (arrays of shape (..., 2))."""
    return np.stack([-a[..., 1], a[..., 0]], axis=-1)


def vibrating_state(mech, rng):
    """The first three sine modes with random amplitudes up to 1 % of L3 (3 mm on the
    thesis coupler, slopes up to 0.03), falling as 1/k^2, each moving at its own
    pinned-beam frequency, plus 1e-4 of that at every station."""
    k = np.arange(1, 4)
    shapes = np.sin(np.outer(stations(mech.n_masses, mech.L3) / mech.L3, np.pi * k))
    scale = 0.01 * mech.L3 / k**2
    v = shapes @ (scale * rng.uniform(-1, 1, 3))
    vd = shapes @ (scale * pinned_beam_frequencies(mech, 3) * rng.uniform(-1, 1, 3))
    v += 1e-4 * np.abs(v).max() * rng.normal(size=v.size)
    vd += 1e-4 * np.abs(vd).max() * rng.normal(size=vd.size)
    return v, vd


def slopes(mech, q):
    """(node spacings h, slopes dq/dx of the segments) of the piecewise-linear q through
    the nodes 0, x_1..x_n, L3 with q = 0 at both pins."""
    nodes = np.concatenate([[0.0], stations(mech.n_masses, mech.L3), [mech.L3]])
    h = np.diff(nodes)
    return h, np.diff(np.concatenate([[0.0], q, [0.0]])) / h


def frame(kin):
    """Unit vectors e3 (A to B along the chord) and perp(e3) of the first column."""
    e3 = np.array([kin["cos3"][0], kin["sin3"][0]])
    return e3, perp(e3)


def solved(mech, theta2, v, vd, foreshortening=True):
    """The solved accelerations, the kinematics at them and the joint forces of the
    coupler (F23, F43, fixed frame), with e3 and perp(e3)."""
    vdd = fs.accelerations(mech, theta2, v, vd, foreshortening)
    kin = kinematics_at(mech, theta2, v, vd, vdd, foreshortening)
    _, (F23x, F23y, F43x, F43y) = fs.residual(
        mech, theta2, v, vd, vdd[:, None], foreshortening, forces=True
    )
    ex, ey = frame(kin)
    F23 = F23x[0] * ex + F23y[0] * ey
    F43 = F43x[0] * ex + F43y[0] * ey
    return vdd, kin, F23, F43, ex, ey


def fixed_frame(mech, theta2, kin, ex, ey):
    """Velocities and accelerations of the masses (n, 2) and of B (2,) in the fixed frame,
    implied by ``kinematics``: r = X e3 + v perp(e3) from A, so dr/dt = (dX/dt - omega3 v)
    e3 + (dv/dt + omega3 X) perp(e3), and B = A + c e3; the accelerations are the chord
    frame's components turned into the fixed frame."""
    L2, w2 = mech.L2, mech.omega2
    vA = L2 * w2 * np.array([-math.sin(theta2), math.cos(theta2)])
    om3, X, v = kin["omega3"][0], kin["X"][:, 0], kin["v"][:, 0]
    vel = vA + np.outer(kin["Xd"][:, 0] - om3 * v, ex) + np.outer(kin["vd"][:, 0] + om3 * X, ey)
    vB = vA + kin["cd"][0] * ex + kin["c"][0] * om3 * ey
    acc = np.outer(kin["ax"][:, 0], ex) + np.outer(kin["ay"][:, 0], ey)
    aB = kin["aBx"][0] * ex + kin["aBy"][0] * ey
    return vel, vB, acc, aB


def kinematics_at(mech, theta2, v, vd, vdd, foreshortening=True):
    """``kinematics`` of one state, with its v and dv/dt kept in the dict."""
    kin = fs.kinematics(mech, theta2, v[:, None], vd[:, None], vdd[:, None], foreshortening)
    kin["v"], kin["vd"] = v[:, None], vd[:, None]
    return kin


# 1. The thesis model ---------------------------------------------------------------------


@pytest.mark.parametrize("geometry, branch", CASES)
def test_without_foreshortening_it_is_the_thesis_reference(geometry, branch):
    """With u = delta = 0 the free body is the thesis model's, which
    ``reference.accelerations`` / ``joint_forces`` solve by their own route
    (``_four_bar_state``: the rigid loop, the rocker's condition on F43). Equal to 1e-10
    of the largest entry, at the solution and at a common trial (so that a difference in
    the forces is not hidden behind one in the solve); measured: below 1e-14
    (accelerations) and 2e-15 (forces). With foreshortening the model is not that one: on
    the same states the accelerations differ by more than 1e-4 of the largest (measured
    1.2e-3 ... 0.28), but at rest (v = dv = 0: c = L3, dc/dt = d2c/dt2 = 0) they agree to
    rounding again (measured 4e-14; the two solves differ in their steps)."""
    mech = four_bar(geometry, branch)
    rng = np.random.default_rng(len(geometry) + 10 * len(branch))
    zero = np.zeros(mech.n_masses)
    for theta2 in rng.uniform(0, 2 * math.pi, 3):
        v, vd = vibrating_state(mech, rng)
        ours = fs.accelerations(mech, theta2, v, vd, foreshortening=False)
        thesis, forces = reference.accelerations(mech, theta2, v, vd)
        assert np.abs(ours - thesis).max() <= 1e-10 * np.abs(thesis).max()
        _, f = fs.residual(mech, theta2, v, vd, thesis[:, None], False, forces=True)
        f = np.array([q[0] for q in f])
        forces = np.array(forces)
        assert np.abs(f - forces).max() <= 1e-10 * np.abs(forces).max()
        trial = rng.normal(size=mech.n_masses) * np.abs(thesis).max()
        _, f = fs.residual(mech, theta2, v, vd, trial[:, None], False, forces=True)
        f = np.array([q[0] for q in f])
        forces = np.array(reference.joint_forces(mech, theta2, v, vd, trial))
        assert np.abs(f - forces).max() <= 1e-10 * np.abs(forces).max()
        # The foreshortening model is a different one on a vibrating state ...
        full = fs.accelerations(mech, theta2, v, vd, foreshortening=True)
        assert np.abs(full - thesis).max() > 1e-4 * np.abs(thesis).max()
        # ... and the same one at rest.
        rest = fs.accelerations(mech, theta2, zero, zero, foreshortening=True)
        rest_thesis, _ = reference.accelerations(mech, theta2, zero, zero)
        assert np.abs(rest - rest_thesis).max() <= 1e-10 * np.abs(rest_thesis).max()


# 2. The loop closure ---------------------------------------------------------------------


@pytest.mark.parametrize("geometry, branch", CASES)
def test_b_closes_the_loop_with_the_shortened_chord(geometry, branch):
    """B of ``positions`` is at the chord c = L3 - 1/2 sum h s^2 from A (computed here from
    the slopes of the piecewise-linear deflection) and at L4 from O4, on the branch's side
    of the line A -> O4 (open: left, cross product > 0). The masses sit at v_i off the
    chord A-B and at X_i = x_i - u_i along it (u_i = 1/2 sum_{k <= i} h_k s_k^2), so each
    segment between nodes is (h (1 - s^2/2), h s) in the chord frame: its length is
    h sqrt(1 + s^4/4) exactly (inextensible to second order, as the model intends). At
    v = 0, B is the rigid linkage's of ``reference`` (A + L3 e3). All to rounding, 1e-13
    of L3 (measured: below 4e-16); the chord is shorter than L3 by 1e-6 of it or more
    here (measured 1.0e-5 ... 2.5e-4), far above that."""
    mech = four_bar(geometry, branch)
    L1, L2, L3, L4 = mech.lengths
    O4 = np.array([L1, 0.0])
    rng = np.random.default_rng(7 + len(geometry) + len(branch))
    for theta2 in np.linspace(0.0, 2 * math.pi, 7):
        A = L2 * np.array([math.cos(theta2), math.sin(theta2)])
        v, _ = vibrating_state(mech, rng)
        masses, B = fs.positions(mech, theta2, v)
        h, s = slopes(mech, v)
        c = L3 - 0.5 * np.sum(h * s * s)
        assert L3 - c > 1e-6 * L3
        assert abs(np.hypot(*(B - A)) - c) <= 1e-13 * L3
        assert abs(np.hypot(*(B - O4)) - L4) <= 1e-13 * L3
        assert BRANCHES[branch] * cross(O4 - A, B - A) > 0
        e3 = (B - A) / np.hypot(*(B - A))
        assert np.abs(cross(e3, masses - A) - v).max() <= 1e-13 * L3
        u = np.cumsum(0.5 * h * s * s)[:-1]
        X = stations(mech.n_masses, L3) - u
        assert np.abs((masses - A) @ e3 - X).max() <= 1e-13 * L3
        nodes = np.vstack([A, masses, B])
        lengths = np.hypot(*np.diff(nodes, axis=0).T)
        assert np.abs(lengths - h * np.sqrt(1 + s**4 / 4)).max() <= 1e-13 * L3
        # At rest: the rigid linkage.
        th3 = reference._four_bar_solution(mech, theta2)[0]
        _, B0 = fs.positions(mech, theta2, np.zeros(mech.n_masses))
        assert np.abs(B0 - (A + L3 * np.array([math.cos(th3), math.sin(th3)]))).max() <= (
            1e-13 * L3
        )


# 3. The rates against differences of the positions --------------------------------------


def trajectory_differences(mech, theta0, v0, vd0, vdd0, tau):
    """Central differences, step tau [s], of B's and the masses' positions along
    theta2 = theta0 + omega2 t, v(t) = v0 + vd0 t + vdd0 t^2/2: velocities and
    accelerations at t = 0, masses (n, 2) and B (2,) each."""
    at = []
    for t in (-tau, 0.0, tau):
        masses, B = fs.positions(mech, theta0 + mech.omega2 * t, v0 + vd0 * t + vdd0 * t * t / 2)
        at.append(np.vstack([masses, B]))
    vel = (at[2] - at[0]) / (2 * tau)
    acc = (at[2] - 2 * at[1] + at[0]) / tau**2
    return vel[:-1], vel[-1], acc[:-1], acc[-1]


@pytest.mark.parametrize("geometry, branch", CASES)
def test_the_rates_are_the_derivatives_of_the_positions(geometry, branch):
    """Along a prescribed motion through the solved state (its v, dv/dt, and ddv the
    solved accelerations), the velocities and accelerations of the masses and of B that
    ``kinematics`` implies (its chord-frame accelerations turned into the fixed frame; B's
    also from the rocker, L4 omega4 n4 and L4 alpha4 n4 - L4 omega4^2 e4, to rounding)
    equal central differences of ``positions``, which close the loop from the deflections
    alone.

    Central differences err by tau^2 f'''/6 and tau^2 f''''/12 (f the positions): at
    omega2 tau = 2e-3 and 1e-3 the gap falls by 4 (observed order 2.00, asserted in
    [1.9, 2.1]) and is below 1e-3 of the largest velocity or acceleration (measured: up to
    1.8e-5 and 2.6e-4), and Richardson's (4 D(tau/2) - D(tau))/3, which cancels the tau^2
    term, meets the implied rates to 1e-8 of the largest (measured: below 1.0e-9 and
    8.7e-10). Rounding, 1e-16 m / tau^2 ~ 1e-7 m/s^2 at the smaller step, is 1e-10 of the
    accelerations (700 m/s^2 and more). A missing or wrong term (d2c/dt2 or the Coriolis
    2 dc/dt omega3 in alpha3 and alpha4; the rigid L3 in the loop) leaves a gap of that
    term's size, which does not fall with tau."""
    mech = four_bar(geometry, branch)
    L4 = mech.lengths[3]
    rng = np.random.default_rng(3 + len(geometry) + len(branch))
    for theta0 in rng.uniform(0, 2 * math.pi, 2):
        v0, vd0 = vibrating_state(mech, rng)
        vdd0, kin, _, _, ex, ey = solved(mech, theta0, v0, vd0)
        vel, vB, acc, aB = fixed_frame(mech, theta0, kin, ex, ey)
        e4 = np.array([kin["cos4"][0], kin["sin4"][0]])
        om4, al4 = kin["omega4"][0], kin["alpha4"][0]
        rocker_vB = L4 * om4 * perp(e4)
        rocker_aB = L4 * al4 * perp(e4) - L4 * om4**2 * e4
        # B's from the chord frame and from the rocker: the same point, to rounding.
        assert np.abs(vB - rocker_vB).max() <= 1e-12 * np.abs(vB).max()
        assert np.abs(aB - rocker_aB).max() <= 1e-12 * np.abs(aB).max()
        implied = (np.vstack([vel, vB]), np.vstack([acc, aB]))
        differences = []
        for tau in np.array([2e-3, 1e-3]) / mech.omega2:
            fd_vel, fd_vB, fd_acc, fd_aB = trajectory_differences(mech, theta0, v0, vd0, vdd0, tau)
            differences.append((np.vstack([fd_vel, fd_vB]), np.vstack([fd_acc, fd_aB])))
        for q in (0, 1):  # velocities, accelerations
            scale = np.abs(implied[q]).max()
            coarse, fine = (np.abs(d[q] - implied[q]).max() for d in differences)
            order = math.log2(coarse / fine)
            richardson = (4 * differences[1][q] - differences[0][q]) / 3
            assert coarse <= 1e-3 * scale, (q, coarse / scale)
            assert 1.9 <= order <= 2.1, (q, order)
            assert np.abs(richardson - implied[q]).max() <= 1e-8 * scale, q


# 4. The balances of the solved motion ----------------------------------------------------


@pytest.mark.parametrize("geometry, branch", CASES)
@pytest.mark.parametrize("foreshortening", [True, False])
def test_the_solved_motion_satisfies_the_balances(geometry, branch, foreshortening):
    """In the fixed frame, with the solved accelerations and the joint forces of the
    residual (F43 on the coupler by the rocker, F34 = -F43):

    - the rocker about O4: I4 alpha4 = (L4 e4 x F34)_z = L4 (F34 . n4);
    - the coupler: sum m a_i = F23 + F43, and about A, sum (r_i - A) x m a_i =
      (B - A) x F43, at the deformed positions of ``positions``;
    - the bending equation EI (K v)_i = M_i, M_i = sum (r_i - r_j) x G_j over the forces
      G_j at r_j left of the cut at mass i (F23 at A, -m a_j, j <= i): 2.78's sagging
      sign, written here in the fixed frame; and minus the same sum over those right of
      it (F43 at B, j > i).

    Each to rounding: 1e-12 of the sum of the magnitudes of its terms (measured: up to
    1.1e-14 for the rocker, 2e-16 for the coupler, 3e-16 for the bending moments, which
    are 6e-5 ... 0.15 of that sum)."""
    mech = four_bar(geometry, branch)
    m, L4, n = mech.M3 / mech.n_masses, mech.lengths[3], mech.n_masses
    rng = np.random.default_rng(11 + len(geometry) + len(branch))
    K = reference.difference_matrix(n, mech.L3)
    for theta2 in rng.uniform(0, 2 * math.pi, 3):
        v, vd = vibrating_state(mech, rng)
        vdd, kin, F23, F43, ex, ey = solved(mech, theta2, v, vd, foreshortening)
        _, _, acc, _ = fixed_frame(mech, theta2, kin, ex, ey)
        masses, B = fs.positions(mech, theta2, v, foreshortening)
        A = mech.L2 * np.array([math.cos(theta2), math.sin(theta2)])
        e4 = np.array([kin["cos4"][0], kin["sin4"][0]])
        # The rocker.
        I4_al4 = mech.I4 * kin["alpha4"][0]
        moment4 = L4 * (-F43) @ perp(e4)
        assert abs(I4_al4 - moment4) <= 1e-12 * (abs(I4_al4) + abs(moment4))
        # The coupler's forces and moments about A.
        ma = m * acc
        scale = np.abs(ma).sum() + np.abs(F23).sum() + np.abs(F43).sum()
        assert np.abs(ma.sum(0) - F23 - F43).max() <= 1e-12 * scale
        arms = masses - A
        moments = cross(arms, ma)
        moment43 = cross(B - A, F43)
        scale = np.abs(moments).sum() + abs(moment43)
        assert abs(moments.sum() - moment43) <= 1e-12 * scale
        # The bending moments, from the left and from the right of each cut.
        EIKv = mech.EI * (K @ v)
        for i in range(n):
            r = masses[i]
            left = cross(r - A, F23) - cross(r - masses[: i + 1], ma[: i + 1]).sum()
            right = cross(r - B, F43) - cross(r - masses[i + 1 :], ma[i + 1 :]).sum()
            size = (
                np.hypot(*(A - masses[i])) * np.hypot(*F23)
                + np.hypot(*(B - masses[i])) * np.hypot(*F43)
                + np.sum(np.hypot(*(masses - masses[i]).T) * np.hypot(*ma.T))
            )
            assert abs(left - EIKv[i]) <= 1e-12 * size
            # The whole coupler's moment about r_i vanishes: the right part's is -M_i.
            assert abs(-right - EIKv[i]) <= 1e-12 * size


# 5. The crank's power --------------------------------------------------------------------


def energy(mech, theta2, v, vd, foreshortening):
    """Kinetic energy of the coupler's masses and of the rocker, and the lumped elastic
    energy 1/2 v^T (m S) v (S = ``reference.stiffness_per_mass``) [J]."""
    m = mech.M3 / mech.n_masses
    zero = np.zeros_like(v)
    kin = kinematics_at(mech, theta2, v, vd, zero, foreshortening)
    ex, ey = frame(kin)
    vel, _, _, _ = fixed_frame(mech, theta2, kin, ex, ey)
    T3 = 0.5 * m * np.sum(vel * vel)
    T4 = 0.5 * mech.I4 * kin["omega4"][0] ** 2
    V = 0.5 * m * v @ (reference.stiffness_per_mass(mech) @ v)
    return T3 + T4 + V


@pytest.mark.parametrize("geometry, branch", CASES)
@pytest.mark.parametrize("foreshortening", [True, False])
def test_the_crank_power_is_the_rate_of_the_energy_and_the_links_remainder(
    geometry, branch, foreshortening
):
    """T2 omega2 = d/dt (T3 + T4 + V) + P_r, with P_r derived here.

    The massless beam carries the forces G_0 = F23 at A, G_j = -m a_j at mass j (the
    D'Alembert forces), G_{n+1} = F43 at B; they sum to zero with zero moment (the
    coupler's balances), so their power sum G_k . dr_k/dt is the same in every rigidly
    moving frame. In the fixed frame it is F23 . v_A + F43 . v_B - sum m a_j . v_j =
    T2 omega2 - dT4/dt - dT3/dt (T2 = (r_A x F23)_z, the crank massless; the rocker's
    I4 alpha4 omega4 = F34 . v_B; dT3/dt = sum m a . v). In the chord frame (A fixed),
    with the links l_k = r_k - r_{k-1} and R_k = sum_{j >= k} G_j the force across link k,
    it is sum_k R_k . dl_k/dt, and the cut moments obey M_k - M_{k-1} = -(l_k x R_k)_z
    (M_0 = M_{n+1} = 0). With EI (K v)_i = M_i and (K v)_i = (s_{i+1} - s_i)/w_i
    (w_i = (h_i + h_{i+1})/2, the three-point formula 2.82), summing by parts gives
    dV/dt + P_r with V = 1/2 EI sum w_i (K v)_i^2 and:

    - thesis model, l_k = h_k (1, s_k): P_r = sum_k h_k s_k (ds_k/dt) R_kx, the axial
      force's power on the links' stretch (second order in s);
    - foreshortening model, l_k = h_k (1 - s_k^2/2, s_k): P_r = 1/2 sum_k h_k s_k^2
      (ds_k/dt) R_ky, what is left of it (fourth order: the links stretch as
      h sqrt(1 + s^4/4)).

    V is the lumped energy 1/2 v^T (m S) v (S = ``reference.stiffness_per_mass``): both
    are EI v^T K^T W K v / 2, equal to 1e-12 (measured 3e-14; W = diag w_i). So the lumped
    elastic energy is the potential of the difference formula's moments, M_i =
    dV/d(s_{i+1} - s_i), but the balance is exact only with P_r.

    d/dt (T3 + T4 + V) by central differences along v0 + vd0 t + vdd0 t^2/2 (its first
    derivative at t = 0 is the solved motion's) at omega2 tau = 4e-5 and 2e-5: the gap to
    T2 omega2 - P_r falls as tau^2 (observed order 1.997 ... 2.001, asserted in [1.9,
    2.1]; the gap below 1e-5 of the scale |T2 omega2| + |dV/dt|, measured 1.2e-6) and
    Richardson's extrapolation meets it to 1e-9 of the scale (measured 1.3e-10; rounding
    1e-16 E / tau ~ 1e-11 W). P_r is needed: it is 100 times that bound or more (measured
    9e-7 ... 8e-5 of the scale for the foreshortening model, 2e-4 ... 5e-3 for the
    thesis model)."""
    mech = four_bar(geometry, branch)
    m, n, L2, w2 = mech.M3 / mech.n_masses, mech.n_masses, mech.L2, mech.omega2
    K = reference.difference_matrix(n, mech.L3)
    rng = np.random.default_rng(5 + len(geometry) + len(branch))
    for theta2 in rng.uniform(0, 2 * math.pi, 2):
        v, vd = vibrating_state(mech, rng)
        vdd, kin, F23, F43, ex, ey = solved(mech, theta2, v, vd, foreshortening)
        _, _, acc, _ = fixed_frame(mech, theta2, kin, ex, ey)
        A = L2 * np.array([math.cos(theta2), math.sin(theta2)])
        power = w2 * cross(A, F23)
        # The elastic energy two ways.
        h, s = slopes(mech, v)
        _, sd = slopes(mech, vd)
        w = (h[:-1] + h[1:]) / 2
        V_formula = 0.5 * mech.EI * np.sum(w * (K @ v) ** 2)
        V_lumped = 0.5 * m * v @ (reference.stiffness_per_mass(mech) @ v)
        assert abs(V_formula - V_lumped) <= 1e-12 * V_lumped
        dV = mech.EI * np.sum(w * (K @ v) * (K @ vd))
        # The force across each link, chord frame: R_k = sum_{j >= k} G_j.
        G = np.vstack([-m * acc, F43])
        R = np.cumsum(G[::-1], axis=0)[::-1]
        Rx, Ry = R @ ex, R @ ey
        if foreshortening:
            remainder = 0.5 * np.sum(h * s * s * sd * Ry)
        else:
            remainder = np.sum(h * s * sd * Rx)
        rates = []
        for tau in np.array([4e-5, 2e-5]) / w2:
            later = (v + vd * tau + vdd * tau**2 / 2, vd + vdd * tau)
            earlier = (v - vd * tau + vdd * tau**2 / 2, vd - vdd * tau)
            E = [
                energy(mech, theta2 + w2 * t, *q, foreshortening)
                for t, q in ((tau, later), (-tau, earlier))
            ]
            rates.append((E[0] - E[1]) / (2 * tau))
        scale = abs(power) + abs(dV)
        coarse, fine = (abs(power - dE - remainder) for dE in rates)
        richardson = (4 * rates[1] - rates[0]) / 3
        assert coarse <= 1e-5 * scale
        assert 1.9 <= math.log2(coarse / fine) <= 2.1
        assert abs(power - richardson - remainder) <= 1e-9 * scale
        assert abs(remainder) >= 100 * 1e-9 * scale


# 6. Through the integrators ---------------------------------------------------------------


def test_its_midpoint_history_integrates_its_own_equations():
    """``midpoint_history`` (classical RK4, step set by the highest lumped frequency) of
    the four-bar over one revolution from rest, against scipy's DOP853 (rtol 1e-11) on
    ``first_order_rhs``: within 1e-3 of the peak at 360 samples a revolution (step
    T/360, omega_max h = 0.44; measured 3.1e-4), and more than 8 times closer than at 90
    samples (step T/180; measured 3.7e-3, a ratio of 11.9: RK4's 16 once omega_max h is
    small). The foreshortening model's history is not the thesis model's: they differ by
    more than 10 times that bound (measured 1.8 % of the peak)."""
    from scipy.integrate import solve_ivp

    mech = FourBar(n_masses=3, branch="crossed")
    theta2, coarse = fs.midpoint_history(mech, cycles=1, samples_per_cycle=90)
    _, fine = fs.midpoint_history(mech, cycles=1, samples_per_cycle=360)
    t = theta2 / mech.omega2
    exact = solve_ivp(
        fs.first_order_rhs(mech),
        (0.0, t[-1]),
        np.zeros(2 * mech.n_masses),
        method="DOP853",
        t_eval=t,
        rtol=1e-11,
        atol=1e-14,
    ).y[mech.n_masses // 2]
    peak = np.abs(exact).max()
    fine_error = np.abs(fine[::4] - exact).max()
    assert fine_error <= 1e-3 * peak
    assert np.abs(coarse - exact).max() > 8 * fine_error
    _, thesis = fs.midpoint_history(mech, cycles=1, samples_per_cycle=90, foreshortening=False)
    assert np.abs(thesis - coarse).max() > 1e-2 * peak


def test_it_refuses_an_elastic_rocker():
    # The rocker's own beam is ``verification.four_bar_elastic``'s; here it would be taken
    # for rigid and silently wrong.
    mech = FourBar(rocker_n_masses=3)
    with pytest.raises(ValueError, match="rigid rocker"):
        fs.accelerations(mech, 0.0, np.zeros(mech.n_masses), np.zeros(mech.n_masses))
