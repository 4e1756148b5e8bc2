"""The four-bar with a rigid coupler and an elastic rocker (``FourBar(n_masses=0)``): its
kernel against the stiff elastic coupler's, its steady state and stability, its datasets
and its refusals."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import flexmech
from flexmech.errors import ParameterError
from flexmech.model.four_bar import FourBar
from flexmech.solve.drivers import histories, midpoint, response, run_case
from flexmech.solve.settings import Settings
from flexmech.verification import four_bar_elastic
from flexmech.verification import four_bar_rigid_coupler as dense

from .test_four_bar import branches, lengths
from .test_lumped import highest_frequency, modal_state


@settings(max_examples=40, deadline=None)
@given(
    n4=st.integers(1, 9),
    theta2=st.floats(0.0, 2 * math.pi),
    lengths=lengths(),
    branch=branches,
    stiffer=st.floats(0.2, 5.0),
    inertia=st.floats(0.02, 0.3),
    omega2=st.floats(1.0, 200.0),
    nonlinear=st.booleans(),
    seed=st.integers(0, 2**32 - 1),
)
def test_the_kernel_equals_the_dense_reference(
    n4, theta2, lengths, branch, stiffer, inertia, omega2, nonlinear, seed
):
    """The rocker's accelerations and the eight joint forces against
    ``verification.four_bar_rigid_coupler`` (every balance of the rigid coupler and the
    elastic rocker, solved densely, sharing no code with the kernels), on random valid
    four-bars, rocker stiffnesses, coupler inertias and states, both models: equal to
    rounding, 1e-12 of the largest term as the elastic coupler's test."""
    L1, L2, L4 = lengths
    mech = FourBar(
        n_masses=0,
        length_ratio=L2,
        ground_ratio=L1,
        rocker_ratio=L4,
        branch=branch,
        omega2=omega2,
        rocker_n_masses=n4,
        rocker_E=6.9e10 * stiffer,
        coupler_inertia_ratio=inertia,
    )
    rocker = four_bar_elastic.ElasticRocker(n_masses=n4, E=6.9e10 * stiffer)
    w, wd = modal_state(mech.rocker_beam(), np.random.default_rng(seed))
    model = "nonlinear" if nonlinear else "linear"
    a, f = response(mech, theta2, w, wd, model)
    IG = mech.I3
    wdd = dense.accelerations(mech, rocker, theta2, w, wd, not nonlinear, coupler_inertia=IG)
    jf = dense.joint_forces(mech, rocker, theta2, w, wd, wdd, not nonlinear, coupler_inertia=IG)
    rigid = (mech.L2 + mech.L3 + mech.lengths[3]) * omega2**2
    acc_scale = rigid + highest_frequency(mech.rocker_beam()) ** 2 * np.max(np.abs(w))
    assert np.max(np.abs(a - wdd)) <= 1e-12 * acc_scale
    expected = np.r_[jf.F23, jf.F43, jf.F14, jf.F34]
    assert np.max(np.abs(f - expected)) <= 1e-12 * (mech.M3 + mech.M4) * acc_scale


@pytest.mark.parametrize("model", ["nonlinear", "linear"])
def test_a_rigid_coupler_is_the_stiff_elastic_couplers_limit(model):
    """The rigid coupler is the elastic one with E3 x 1e6, of the same mass and inertia
    (the lumped bar's about its centre, M3 L3^2 (1 - 1/n3^2)/12), the rocker elastic in
    both: the same equations through another path of the kernel (the coupler's own solve,
    its deflections ~1e-6 of the flexible one's). Both by generalized-alpha at the same
    steps (rho_inf 0.5 damps the stiff coupler's start, undeformed under rigid loads that
    are not zero at theta2 = 0: measured 0.15, 1e-3, 2e-5, 6e-7 of the force scale at
    samples 0-3, then 1.5e-8). The rocker's midpoint within 1e-7 of its peak (measured
    2.9e-9), every joint force and the torque within 1e-6 of their peaks from sample 8."""
    n3 = 5
    rigid = FourBar(n_masses=0, rocker_n_masses=5, coupler_inertia_ratio=(1 - 1 / n3**2) / 12)
    stiff = FourBar(n_masses=n3, rocker_n_masses=5, E=6.9e16, rocker_E=6.9e10)
    settings = Settings(
        cycles=1, integrator="generalized-alpha", steps_per_cycle=16000, model=model, rho_inf=0.5
    )
    a, b = run_case(rigid, settings), run_case(stiff, settings)
    w = midpoint(a.V)
    assert np.abs(w).max() > 1e-3  # the rocker bends
    assert np.abs(w - midpoint(b.V[:, n3:])).max() <= 1e-7 * np.abs(w).max()
    fa, _, ta = histories(rigid, a, model)
    fb, _, tb = histories(stiff, b, model)
    assert np.abs(fa - fb)[8:].max() <= 1e-6 * np.abs(fa).max()
    assert np.abs(ta - tb)[8:].max() <= 1e-6 * np.abs(ta).max()
    # The flexible coupler differs (the linearised rocker is driven by the rigid phi: the
    # same for any coupler, its joint forces not).
    flexible = run_case(stiff.replace(E=6.9e10), settings)
    ff, _, _ = histories(stiff, flexible, model)
    assert np.abs(fa - ff).max() > 1e-2 * np.abs(fa).max()
    if model == "nonlinear":
        assert np.abs(w - midpoint(flexible.V[:, n3:])).max() > 1e-2 * np.abs(w).max()


def test_the_rigid_couplers_dataset_and_command_line(tmp_path):
    from flexmech.cli import main
    from flexmech.io.storage import read_dataset

    ds = flexmech.simulate(linkage="four-bar", n_masses=0, rocker_n_masses=5, cycles=0.5)
    assert "deflection" not in ds and "station" not in ds.dims
    assert ds.attrs["coupler"] == "rigid" and ds.attrs["rocker"] == "elastic"
    mech = FourBar(n_masses=0, rocker_n_masses=5)
    assert float(ds["coupler_inertia"]) == pytest.approx(mech.M3 * mech.L3**2 / 12)
    assert dict(ds["rocker_deflection"].sizes) == {"crank_angle": 181, "rocker_station": 5}
    out = tmp_path / "rc.nc"
    args = ["simulate", "--linkage", "four-bar", "--n-masses", "0", "--rocker-masses", "5"]
    assert main([*args, "--cycles", "0.5", "-o", str(out)]) == 0
    assert float(read_dataset(out)["rocker_midpoint_deflection"][-1]) == pytest.approx(
        float(ds["rocker_midpoint_deflection"][-1])
    )


def test_the_elastic_rocker_is_what_the_checks_and_the_damping_see():
    """With the coupler rigid, the rocker's first mode is the one a damping ratio and the
    speed ratio refer to: Rayleigh's zeta_1 = alpha/(2 w1) + beta w1/2 (Chopra 11.4) is the
    one asked for at the rocker's w1 = pi^2 sqrt(E I4/(rho A4 L4^4)); the stability
    dataset's speed ratio is omega2 over it, and its doubts are the rocker's."""
    from flexmech.studies.stability import stability_dataset

    mech = FourBar(n_masses=0, rocker_n_masses=3, rocker_h=0.001, omega2=120.0)
    L4 = mech.rocker_ratio * mech.L3
    w1 = math.pi**2 * math.sqrt(mech.E * 0.001**2 / 12 / (mech.rho * L4**4))
    damped = mech.with_damping_ratio(0.05)
    zeta = damped.rayleigh_alpha / (2 * w1) + damped.rayleigh_beta * w1 / 2
    assert zeta == pytest.approx(0.05, rel=1e-12)
    ds = stability_dataset(mech)
    assert float(ds["speed_ratio"]) == pytest.approx(120.0 / w1, rel=1e-12)
    assert float(ds["coupler_inertia"]) == pytest.approx(mech.I3)
    assert "the elastic rocker: crank speed near" in ds.attrs["warnings"]
    assert "coupler too thick" not in ds.attrs.get("warnings", "")


def test_what_has_no_elastic_link_says_so():
    # Both links rigid is the rigid four-bar, a rigid coupler the rigid slider-crank
    # (tests/test_rigid_linkages.py).
    assert FourBar(n_masses=0).link_beams() == flexmech.Mechanism(n_masses=0).link_beams() == ()
    with pytest.raises(ParameterError, match="n_masses = -1 is not allowed: .* whole number >= 0"):
        flexmech.simulate(n_masses=-1)
    with pytest.raises(ParameterError, match="coupler_inertia_ratio = 0.0 is not allowed"):
        FourBar(n_masses=0, rocker_n_masses=3, coupler_inertia_ratio=0.0)
    # 0 in the forms every whole number takes.
    assert FourBar(rocker_n_masses="0.0").rocker_n_masses == 0
    assert FourBar(n_masses="0e0", rocker_n_masses=0.0).n_coordinates == 0


def test_shooting_and_floquet_take_the_rocker_alone():
    """The damped linkage's periodic state by shooting is the one integration settles to;
    undamped and slow, its largest Floquet modulus is 1 (a stable linear periodic system
    conserves its symplectic structure: every multiplier on the unit circle)."""
    from flexmech.solve import shooting
    from flexmech.solve.floquet import largest_modulus

    mech = FourBar(n_masses=0, rocker_n_masses=5)
    assert largest_modulus(mech) == pytest.approx(1.0, abs=1e-9)
    damped = mech.with_damping_ratio(0.05)
    v0, vd0, residuals = shooting.shoot(damped)
    assert residuals[-1] <= 1e-10
    run = run_case(damped, Settings(cycles=1.0), v0, vd0)
    settled, _ = shooting.settled(damped)
    assert np.abs(midpoint(run.V) - settled).max() <= 1e-7 * np.abs(settled).max()


def test_a_sweep_takes_the_rigid_coupler_beside_elastic_ones():
    # An n_masses axis with 0: the rigid coupler's cases and the elastic coupler's in one
    # sweep (their blocks apart: they share no n). Each case's peak rocker midpoint equals
    # that of its own one-case run at the same step (every step stored), to the bit; the
    # rigid coupler has no deflection to sweep (NaN).
    from flexmech.studies.config import validate_config
    from flexmech.studies.sweep import Sweep, run_summary

    from .test_workflow import reduced_config

    steps = 1440
    sweep = Sweep(
        "t",
        linkage="four-bar",
        axes={"omega2": [30.0, 45.0], "n_masses": [0, 3]},
        mechanism={"rocker_n_masses": 3},
        cycles=0.5,
        steps_per_cycle=steps,
    )
    ds = run_summary(sweep, 0, 4)
    for k in range(4):
        w, n = float(ds["omega2"][k]), int(ds["n_masses"][k])
        one = flexmech.simulate(
            linkage="four-bar",
            omega2=w,
            n_masses=n,
            rocker_n_masses=3,
            cycles=0.5,
            steps_per_cycle=steps,
            samples_per_cycle=steps,
        )
        peak = np.abs(one["rocker_midpoint_deflection"].values).max()
        assert float(ds["peak_rocker_midpoint_deflection"][k]) == peak
        assert np.isnan(float(ds["peak_midpoint_deflection"][k])) == (n == 0)
    # The config: the same axis is taken with an elastic rocker and without one (the rigid
    # four-bar's cases beside the elastic coupler's), and on the slider-crank (the rigid
    # slider-crank's beside them); a negative n is refused in one line.
    config = reduced_config()
    config["sweeps"] = {
        "rc": {
            "linkage": "four-bar",
            "rocker_n_masses": 3,
            "parameters": {"n_masses": [0, 3], "omega2": [40.0]},
        }
    }
    validate_config(config)
    config["sweeps"]["rc"]["rocker_n_masses"] = 0
    validate_config(config)
    config["sweeps"] = {"sc": {"parameters": {"n_masses": [0, 3]}}}
    validate_config(config)
    config["sweeps"] = {"sc": {"parameters": {"n_masses": [-1, 3]}}}
    with pytest.raises(ParameterError, match="n_masses"):
        validate_config(config)
