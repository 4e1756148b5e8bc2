"""The rigid linkages (``n_masses=0``: the slider-crank's coupler rigid; the four-bar's,
its rocker rigid too): no elastic link, an empty state; their joint forces against
Newton-Euler, their crank torque against the rate of their kinetic energy, their datasets,
sweeps and what they refuse."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import flexmech
from flexmech.core.four_bar.kinematics import angles, rates
from flexmech.errors import ParameterError
from flexmech.io.case import JOINT_FORCES
from flexmech.model.four_bar import BRANCHES, FourBar
from flexmech.model.mechanism import Mechanism
from flexmech.solve import floquet, shooting
from flexmech.solve.drivers import response

from .test_four_bar import branches, lengths, rigid_four_bar_forces

EMPTY = np.zeros(0)


@settings(max_examples=40, deadline=None)
@given(
    theta2=st.floats(0.0, 2 * math.pi),
    lengths=lengths(),
    branch=branches,
    kappa3=st.floats(0.02, 0.3),
    kappa4=st.floats(0.05, 1.0),
    mass_ratio=st.floats(0.05, 2.0),
    omega2=st.floats(1.0, 200.0),
)
def test_the_forces_are_newton_eulers(theta2, lengths, branch, kappa3, kappa4, mass_ratio, omega2):
    """The kernel's joint forces on the rigid coupler at A and B against Newton-Euler on
    the rigid coupler (mass M3, inertia I3 about its centre) and the rigid rocker (moment
    about O4), solved as a 4 x 4 linear system in ``test_four_bar.rigid_four_bar_forces``:
    equal to rounding, 1e-12 of their scale (measured: 6e-16 on the default linkage)."""
    L1, L2, L4 = lengths
    mech = FourBar(
        n_masses=0,
        ground_ratio=L1,
        length_ratio=L2,
        rocker_ratio=L4,
        branch=branch,
        coupler_inertia_ratio=kappa3,
        rocker_inertia_ratio=kappa4,
        mass_ratio=mass_ratio,
        omega2=omega2,
    )
    vdd, forces = response(mech, theta2, EMPTY, EMPTY)
    assert vdd.shape == (0,)
    want = rigid_four_bar_forces(mech, theta2, mech.I3)
    scale = (mech.M3 + mech.M4) * (mech.L2 + mech.L3 + mech.lengths[3]) * omega2**2
    assert np.abs(forces - want).max() <= 1e-12 * scale


def kinetic_energy(mech: FourBar, theta2: float) -> float:
    """1/2 M3 |v_G|^2 + 1/2 I3 omega3^2 + 1/2 I4 omega4^2 [J], the crank massless: from the
    loop's angles and rates, v_G = v_A + omega3 k x (L3/2) e3."""
    L1, L2, L3, L4 = mech.lengths
    w = mech.omega2
    th3, th4 = angles(theta2, L1, L2, L3, L4, BRANCHES[mech.branch])
    om3, om4, _, _ = rates(theta2, th3, th4, L2, L3, L4, w)
    vG = L2 * w * np.array([-math.sin(theta2), math.cos(theta2)])
    vG += 0.5 * L3 * om3 * np.array([-math.sin(th3), math.cos(th3)])
    return 0.5 * (mech.M3 * vG @ vG + mech.I3 * om3**2 + mech.I4 * om4**2)


@pytest.mark.parametrize("branch", sorted(BRANCHES))
def test_the_crank_torque_is_the_rate_of_the_kinetic_energy(branch):
    """No gravity, no friction, a constant crank speed: the crank's power tau omega2 is
    dT/dt = omega2 dT/dtheta2 of the linkage's kinetic energy, by central differences of
    ``kinetic_energy`` (step 1e-4 rad: error ~1e-8 of the scale). An independent check of
    the torque (energy, not forces) at every stored angle of a revolution; a torque of
    the wrong sign, or one that left out the rocker's inertia (I4 omega4^2 varies over
    the revolution), fails it."""
    mech = FourBar(n_masses=0, branch=branch, rocker_inertia_ratio=0.5)
    ds = flexmech.simulate(linkage="four-bar", n_masses=0, branch=branch, rocker_inertia_ratio=0.5)
    theta = np.radians(ds["crank_angle"].values)
    d = 1e-4
    power = np.array(
        [(kinetic_energy(mech, t + d) - kinetic_energy(mech, t - d)) / (2 * d) for t in theta]
    )
    torque = ds["crank_torque"].values
    assert np.abs(torque - power).max() <= 1e-7 * np.abs(power).max()
    assert np.abs(power).max() > 0.1  # [N m]: the test is not of zeros


def slider_crank_motion(mech: Mechanism, theta2: float):
    """theta3, omega3, alpha3 of the loop L2 sin theta2 + L3 sin theta3 = e (cos theta3 >
    0), differentiated by hand, and the unit vectors e3, n3."""
    L2, L3, w, e = mech.L2, mech.L3, mech.omega2, mech.e
    th3 = math.asin((e - L2 * math.sin(theta2)) / L3)
    om3 = -L2 * w * math.cos(theta2) / (L3 * math.cos(th3))
    al3 = (L2 * w * w * math.sin(theta2) + L3 * om3 * om3 * math.sin(th3)) / (L3 * math.cos(th3))
    e3 = np.array([math.cos(th3), math.sin(th3)])
    return th3, om3, al3, e3, np.array([-e3[1], e3[0]])


def rigid_slider_crank_forces(mech: Mechanism, theta2: float) -> np.ndarray:
    """Joint forces on the rigid coupler (mass M3, inertia M3 L3^2/12 about G) by
    Newton-Euler, in its frame: F23 + F43 = M3 aG, the moments about G, and the slider's
    balance along its line, -F43_X = M4 aB_X (the guide takes Y)."""
    L2, L3, w = mech.L2, mech.L3, mech.omega2
    _, om3, al3, e3, n3 = slider_crank_motion(mech, theta2)
    aA = -L2 * w * w * np.array([math.cos(theta2), math.sin(theta2)])
    turn = al3 * n3 - om3 * om3 * e3
    aG, aB = aA + 0.5 * L3 * turn, aA + L3 * turn
    rA, rB = -0.5 * L3 * e3, 0.5 * L3 * e3
    A = np.array(
        [
            [1.0, 0.0, 1.0, 0.0],
            [0.0, 1.0, 0.0, 1.0],
            [-rA[1], rA[0], -rB[1], rB[0]],
            [0.0, 0.0, 1.0, 0.0],
        ]
    )
    b = np.array([mech.M3 * aG[0], mech.M3 * aG[1], mech.M3 * L3**2 / 12 * al3, -mech.M4 * aB[0]])
    F23, F43 = np.split(np.linalg.solve(A, b), 2)
    return np.array([F23 @ e3, F23 @ n3, F43 @ e3, F43 @ n3])


@settings(max_examples=40, deadline=None)
@given(
    theta2=st.floats(0.0, 2 * math.pi),
    lam=st.floats(0.05, 0.8),
    offset=st.floats(-0.9, 0.9),
    mass_ratio=st.floats(0.05, 2.0),
    omega2=st.floats(1.0, 200.0),
)
def test_the_slider_cranks_forces_are_newton_eulers(theta2, lam, offset, mass_ratio, omega2):
    """As the four-bar's: the rigid slider-crank (in-line or offset, e/L3 within 0.9 of
    what the crank allows) against ``rigid_slider_crank_forces``, 1e-12 of the scale."""
    e = offset * (1.0 - lam)
    mech = Mechanism(
        n_masses=0, length_ratio=lam, offset_ratio=e, mass_ratio=mass_ratio, omega2=omega2
    )
    vdd, forces = response(mech, theta2, EMPTY, EMPTY)
    assert vdd.shape == (0,)
    want = rigid_slider_crank_forces(mech, theta2)
    scale = (mech.M3 + mech.M4) * (mech.L2 + mech.L3) * omega2**2
    assert np.abs(forces - want).max() <= 1e-12 * scale


@pytest.mark.parametrize("offset_ratio", [0.0, 0.2])
def test_the_slider_cranks_torque_is_the_rate_of_its_kinetic_energy(offset_ratio):
    """tau omega2 = omega2 dT/dtheta2, T = 1/2 M3 |v_G|^2 + 1/2 I3 omega3^2 + 1/2 M4 v_B^2,
    by central differences (as the four-bar's)."""
    mech = Mechanism(n_masses=0, offset_ratio=offset_ratio)

    def energy(theta2):
        _, om3, _, _, n3 = slider_crank_motion(mech, theta2)
        vA = mech.L2 * mech.omega2 * np.array([-math.sin(theta2), math.cos(theta2)])
        vG, vB = vA + 0.5 * mech.L3 * om3 * n3, vA + mech.L3 * om3 * n3
        return 0.5 * (mech.M3 * vG @ vG + mech.I3 * om3**2 + mech.M4 * vB @ vB)

    ds = flexmech.simulate(n_masses=0, offset_ratio=offset_ratio)
    assert ds.attrs["coupler"] == "rigid" and "rigid slider-crank" in ds.attrs["title"]
    theta = np.radians(ds["crank_angle"].values)
    d = 1e-4
    power = np.array([(energy(t + d) - energy(t - d)) / (2 * d) for t in theta])
    assert np.abs(ds["crank_torque"].values - power).max() <= 1e-7 * np.abs(power).max()
    assert np.abs(power).max() > 0.1


def test_the_dataset_command_line_and_sweep(tmp_path, capsys):
    from flexmech.cli import main
    from flexmech.studies.sweep import Sweep, run_summary, sweep_attributes

    ds = flexmech.simulate(linkage="four-bar", n_masses=0, cycles=1)
    assert ds.attrs["coupler"] == "rigid" and ds.attrs["rocker"] == "rigid"
    assert "rigid four-bar" in ds.attrs["title"]
    assert "midpoint_deflection" not in ds and "rocker_deflection" not in ds
    assert ds.sizes["crank_angle"] == 361 and int(ds["status"]) == 0
    # With no elastic link, RK4 has no stability limit: one step per stored sample.
    assert int(ds["steps_per_cycle"]) == 360
    # A sweep's peak forces are the largest magnitudes of the one-case run's at the same
    # steps, every step stored.
    axes = {"omega2": [30.0, 50.0], "n_masses": [0]}
    sweep = Sweep("r", linkage="four-bar", axes=axes, cycles=1, steps_per_cycle=720)
    summary = run_summary(sweep, 0, 2)
    assert summary["steps_per_cycle"].values.tolist() == [720, 720]
    one = flexmech.simulate(
        linkage="four-bar", n_masses=0, omega2=50.0, steps_per_cycle=720, samples_per_cycle=720
    )
    for pin, (x, y) in (("A", JOINT_FORCES[:2]), ("B", JOINT_FORCES[2:])):
        peak = float(np.hypot(one[x], one[y]).max())
        assert float(summary[f"peak_joint_force_{pin}"][1]) == pytest.approx(peak, rel=1e-12)
    assert "of the rigid four-bar" in sweep_attributes(sweep)["title"]
    args = ["simulate", "--linkage", "four-bar", "--n-masses", "0", "--cycles", "0.5"]
    assert main([*args, "-o", str(tmp_path / "r.nc")]) == 0
    assert "peak |crank torque| " in capsys.readouterr().out


RIGID = FourBar(n_masses=0)


@pytest.mark.parametrize(
    "call, what",
    [
        (lambda: RIGID.with_damping_ratio(0.05), "no natural frequency"),
        (lambda: floquet.monodromy(RIGID), "no Floquet multipliers"),
        (lambda: shooting.shoot(RIGID), "no steady state to shoot for"),
        (
            lambda: flexmech.simulate(linkage="four-bar", n_masses=0, model="foreshortening"),
            "not allowed with a rigid coupler",
        ),
    ],
    ids=["damping ratio", "floquet", "shooting", "foreshortening"],
)
def test_what_needs_an_elastic_link_says_so(call, what):
    with pytest.raises(ParameterError, match=what) as info:
        call()
    assert "\n" not in str(info.value)
