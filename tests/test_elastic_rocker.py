"""The four-bar whose rocker is elastic too (``FourBar.rocker_n_masses``): its kernel
against the independent dense reference, its frequencies against the pinned-pinned beam,
its stiff limit against the rigid rocker, and the entry points."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import flexmech
from flexmech.errors import ParameterError
from flexmech.model.four_bar import FourBar
from flexmech.solve.drivers import response
from flexmech.solve.floquet import largest_modulus
from flexmech.studies.axes import chart_points
from flexmech.studies.sweep import Sweep, chunk_summary, run_summary
from flexmech.verification import four_bar_elastic as dense
from flexmech.verification import reference

from .test_four_bar import branches, lengths
from .test_lumped import highest_frequency, modal_state


def rigid_equivalent(mech: FourBar) -> FourBar:
    """The rigid rocker of the elastic one's mass and inertia about O4 (sum m_j x_j^2)."""
    n4 = mech.rocker_n_masses
    return mech.replace(
        rocker_n_masses=0,
        rocker_E=None,
        rocker_rho=None,
        rocker_b=None,
        rocker_h=None,
        mass_ratio=mech.M4 / mech.M3,
        rocker_inertia_ratio=1 / 3 - 1 / (12 * n4**2),
    )


def elastic_four_bar(n3, n4, lengths, branch, omega2, stiffer, thicker) -> FourBar:
    """A valid four-bar of ``tests.test_four_bar.lengths`` (L1, L2, L4 over L3) whose rocker
    is elastic: the coupler's section, its E and h scaled by ``stiffer`` and ``thicker``."""
    L1, L2, L4 = lengths
    return FourBar(
        n_masses=n3,
        length_ratio=L2,
        ground_ratio=L1,
        rocker_ratio=L4,
        branch=branch,
        omega2=omega2,
        rocker_n_masses=n4,
        rocker_E=6.9e10 * stiffer,
        rocker_h=0.00206 * thicker,
    )


#: Random valid elastic four-bars and states for ``elastic_four_bar`` (hypothesis).
ELASTIC_FOUR_BARS = dict(
    n3=st.integers(1, 9),
    n4=st.integers(1, 9),
    theta2=st.floats(0.0, 2 * math.pi),
    lengths=lengths(),
    branch=branches,
    stiffer=st.floats(0.2, 5.0),
    thicker=st.floats(0.5, 2.0),
    omega2=st.floats(1.0, 200.0),
    seed=st.integers(0, 2**32 - 1),
)


@settings(max_examples=60, deadline=None)
@given(**ELASTIC_FOUR_BARS, nonlinear=st.booleans())
def test_the_kernel_equals_the_dense_reference(
    n3, n4, theta2, lengths, branch, stiffer, thicker, omega2, nonlinear, seed
):
    """Both links' accelerations and the eight joint forces (the coupler's at A and B, the
    rocker's at O4 and B) against ``verification.four_bar_elastic``, which assembles every
    balance of both links and solves them densely: equal to rounding, 1e-12 of the largest
    term as the rigid rocker's test (measured: 1e-14)."""
    mech = elastic_four_bar(n3, n4, lengths, branch, omega2, stiffer, thicker)
    rocker = dense.ElasticRocker(n_masses=n4, E=6.9e10 * stiffer, h=0.00206 * thicker)
    rocker = rocker.resolve(mech)
    rng = np.random.default_rng(seed)
    v, vd = modal_state(mech.replace(rocker_n_masses=0), rng)
    w, wd = modal_state(mech.rocker_beam(), rng)
    linear = not nonlinear
    a, f = response(
        mech, theta2, np.r_[v, w], np.r_[vd, wd], "nonlinear" if nonlinear else "linear"
    )
    vdd, wdd = dense.accelerations(mech, rocker, theta2, v, vd, w, wd, linear=linear)
    jf = dense.joint_forces(mech, rocker, theta2, v, vd, w, wd, vdd, wdd, linear=linear)
    rigid = (mech.L2 + mech.L3 + mech.lengths[3]) * omega2**2
    links = (mech.replace(rocker_n_masses=0), mech.rocker_beam())
    acc_scale = rigid + max(
        highest_frequency(m) ** 2 * np.max(np.abs(d)) for m, d in zip(links, (v, w), strict=True)
    )
    assert np.max(np.abs(a - np.r_[vdd, wdd])) <= 1e-12 * acc_scale
    expected = np.r_[jf.F23, jf.F43, jf.F14, jf.F34]
    assert np.max(np.abs(f - expected)) <= 1e-12 * (mech.M3 + mech.M4) * acc_scale


def rocker_first_frequency(n4: int) -> float:
    """The elastic rocker's lowest frequency at rest from the kernel: the linear model's
    Jacobian in the rocker's deflections, the crank all but held (omega2 = 1e-6 rad/s, its
    terms ~1e-12 of the elastic ones), by central differences (exact: it is linear)."""
    mech = FourBar(omega2=1e-6, n_masses=3, rocker_n_masses=n4)
    n = mech.n_coordinates
    J = np.empty((n4, n4))
    for k in range(n4):
        e = np.zeros(n)
        e[3 + k] = 1e-6
        zero = np.zeros(n)
        plus, _ = response(mech, 0.3, e, zero, "linear")
        minus, _ = response(mech, 0.3, -e, zero, "linear")
        J[:, k] = (plus - minus)[3:] / 2e-6
    return float(np.sqrt(np.min(np.linalg.eigvals(-J).real)))


def test_the_rockers_frequencies_converge_to_the_pinned_beams_at_order_2():
    # The rocker, of the coupler's section and material, L4 = 0.9 L3 = 0.27432 m:
    # omega1 = (pi/L4)^2 sqrt(EI/(rho A)) = 389.28 rad/s (the coupler's 315.3 / 0.81).
    mech = FourBar()
    beam = mech.replace(rocker_n_masses=1).rocker_beam()
    exact = (math.pi / mech.lengths[3]) ** 2 * math.sqrt(beam.EI / (beam.rho * beam.A))
    assert exact == pytest.approx(315.3 / 0.81, rel=2e-4)
    ns = (8, 16, 32)
    kernel = [rocker_first_frequency(n) for n in ns]
    # The dense reference's own, from its mass and stiffness matrices of the linkage held
    # at rest (verification.four_bar_elastic.rest_matrices): the same lumped model.
    for n, got in zip(ns, kernel, strict=True):
        mech = FourBar(n_masses=3, rocker_n_masses=n)
        mass, stiffness = dense.rest_matrices(mech, dense.ElasticRocker(n_masses=n))
        lowest = np.sqrt(np.linalg.eigvals(np.linalg.solve(mass[3:, 3:], stiffness[3:, 3:])).real)
        assert got == pytest.approx(lowest.min(), rel=1e-9)
    errors = [abs(f - exact) / exact for f in kernel]
    orders = [math.log2(errors[k] / errors[k + 1]) for k in range(2)]
    # Measured: 1.043e-2, 2.909e-3, 7.653e-4, orders 1.84 and 1.93, tending to 2.
    assert 1.8 < orders[0] < orders[1] < 2.0


@pytest.mark.parametrize("model", ["nonlinear", "foreshortening"])
def test_a_stiff_rocker_is_the_rigid_rocker_of_the_same_inertia(model):
    # E4 x 1e6: the rocker's deflection, quasi-static ~ 1/E4, vanishes and the linkage is
    # the rigid-rocker four-bar of the same mass and inertia about O4. Generalized-alpha
    # (rho_inf 0.5) damps the stiff rocker's start-up transient within 5 samples, as in
    # tests/test_limits.py; from there (measured): the coupler's midpoint within 1.8e-9
    # (foreshortening model: 5.0e-9), the forces and the torque within 3e-8 (6.9e-8) of the
    # rigid rocker's scale. For the foreshortening model the two kernels are independent
    # codes: the rigid rocker's closes the loop on one shortened chord as corrections to
    # the table's terms (``four_bar.chord_terms``), the elastic rocker's closes it anew on
    # two (``two_chord_terms``) and solves four unknowns at B.
    kw = dict(
        linkage="four-bar", cycles=1, integrator="generalized-alpha", rho_inf=0.5, model=model
    )
    peaks = []
    for E4 in (6.9e14, 6.9e16):
        # As the stiff coupler's (tests/test_four_bar.py): the step does not resolve the
        # stiff rocker's modes, which is the point; their vibration is not the result.
        with pytest.warns(flexmech.FlexmechWarning, match="the elastic rocker: time step"):
            stiff = flexmech.simulate(rocker_n_masses=3, rocker_E=E4, **kw)
        peaks.append(float(np.abs(stiff["rocker_deflection"]).max()))
    # The rocker's deflection falls as 1/E4 (measured 1.73e-7, 1.69e-9 m: order 1.00).
    assert math.log10(peaks[0] / peaks[1]) / 2 == pytest.approx(1.0, abs=0.02)
    rigid = flexmech.simulate(**rigid_equivalent(FourBar(rocker_n_masses=3)).as_dict(), **kw)
    mid = stiff["midpoint_deflection"].values
    ref = rigid["midpoint_deflection"].values
    assert np.abs(mid - ref)[5:].max() < 1e-7 * np.abs(ref).max()
    for name in ("joint_force_A_axial", "joint_force_B_transverse", "crank_torque"):
        got, want = stiff[name].values, rigid[name].values
        assert np.abs(got - want)[5:].max() < 1e-6 * np.abs(want).max(), name
    if model == "foreshortening":
        # ... which is not the thesis model's: 1.6 % of the peak from it (measured).
        thesis = flexmech.simulate(
            **rigid_equivalent(FourBar(rocker_n_masses=3)).as_dict(),
            **{**kw, "model": "nonlinear"},
        )
        gap = np.abs(thesis["midpoint_deflection"].values - ref)[5:].max()
        assert gap > 1e-2 * np.abs(ref).max()
        return
    # The thesis-like rocker (the coupler's section and material) does differ: its
    # elasticity moves the coupler's midpoint by 5 % of the rigid rocker's peak.
    elastic = flexmech.simulate(rocker_n_masses=3, linkage="four-bar", cycles=1)
    plain = flexmech.simulate(
        **rigid_equivalent(FourBar(rocker_n_masses=3)).as_dict(), linkage="four-bar", cycles=1
    )
    ref = plain["midpoint_deflection"].values
    assert np.abs(elastic["midpoint_deflection"].values - ref).max() > 2e-2 * np.abs(ref).max()


def test_the_floquet_multipliers_take_the_rocker_along():
    # In the linearised model the coupler feels the rocker only through the rigid axial
    # force at B, so at the same step the coupler's multipliers are the rigid rocker's of
    # the same inertia; a stiff rocker adds only multipliers of modulus 1 (trapezoidal
    # rule, undamped): the largest is the rigid rocker's to rounding.
    omega1 = FourBar(n_masses=3).omega1
    mech = FourBar(n_masses=3, rocker_n_masses=3, rocker_E=6.9e14, omega2=0.7 * omega1)
    got = largest_modulus(mech, steps_per_cycle=720)
    want = largest_modulus(rigid_equivalent(mech), steps_per_cycle=720)
    assert want > 1.5  # omega2/omega1 = 0.7: inside an instability region
    assert got == pytest.approx(want, rel=1e-9)


def test_the_case_dataset_has_the_rockers_variables():
    ds = flexmech.simulate(linkage="four-bar", rocker_n_masses=4, n_masses=5, cycles=0.5)
    assert ds.attrs["rocker"] == "elastic" and "elastic rocker" in ds.attrs["title"]
    assert dict(ds["rocker_deflection"].sizes) == {"crank_angle": 181, "rocker_station": 4}
    assert ds["rocker_x"].values[0] == pytest.approx(0.9 * 0.3048 / 8)
    assert ds["rocker_bending_stress"].attrs["units"] == "Pa"
    mid = ds["rocker_deflection"].values[:, 1:3].mean(axis=1)  # even n4: the middle pair
    np.testing.assert_array_equal(ds["rocker_midpoint_deflection"].values, mid)
    # Each link's moments are EI K v with the reference's own difference matrix (2.82 on
    # the node spacings): measured to 1.3e-15 of the largest.
    mech = FourBar(rocker_n_masses=4, n_masses=5)
    for var, defl, beam in (
        ("bending_moment", "deflection", mech),
        ("rocker_bending_moment", "rocker_deflection", mech.rocker_beam()),
    ):
        K = reference.difference_matrix(beam.n_masses, beam.L3)
        want = beam.EI * ds[defl].values @ K.T
        assert np.abs(ds[var].values - want).max() <= 1e-13 * np.abs(want).max(), var
    # The pin B: the rocker's force there is the coupler's, reversed, in the other frame.
    th3, th4 = [], []
    for t in np.radians(ds["crank_angle"].values):
        c = dense.chords(mech, t)
        th3.append(c.theta3)
        th4.append(c.theta4)
    d = np.array(th3) - np.array(th4)
    F43_n4 = ds["joint_force_B_axial"] * np.sin(d) + ds["joint_force_B_transverse"] * np.cos(d)
    np.testing.assert_allclose(
        ds["rocker_force_B_transverse"], -F43_n4, atol=1e-12 * float(abs(F43_n4).max())
    )


def test_what_does_not_take_an_elastic_rocker_says_so():
    for name in ("mass_ratio", "rocker_inertia_ratio"):
        with pytest.raises(ParameterError, match=f"axis '{name}' is not allowed with an elastic"):
            Sweep(
                "s",
                axes={"omega2": [40.0], name: [0.2, 0.3]},
                mechanism={"rocker_n_masses": 3},
                linkage="four-bar",
            )
        with pytest.raises(ParameterError, match=f"field '{name}' is not allowed with an el"):
            Sweep(
                "s",
                axes={"omega2": [40.0]},
                mechanism={"rocker_n_masses": 3, name: 0.2},
                linkage="four-bar",
            )
    spec = {"linkage": "four-bar", "rocker_n_masses": 3, "n_masses": 3, "speed_ratio": [0.5]}
    with pytest.raises(ParameterError, match="mass_ratio = .* is not allowed with an elastic"):
        chart_points({**spec, "length_ratio": [0.3], "mass_ratio": [0.1]}, {})
    # Without it, the chart's mass ratio is the rocker's own: rho b h L4 / (rho b h L3).
    (_, _, name, second), _ = chart_points({**spec, "length_ratio": [0.3]}, {})
    assert name == "mass_ratio" and second.tolist() == pytest.approx([FourBar().rocker_ratio])
    with pytest.raises(ParameterError, match="model = 'foreshortening' is not allowed"):
        flexmech.simulate(linkage="four-bar", n_masses=0, rocker_n_masses=3, model="foreshortening")
    with pytest.raises(ParameterError, match="rocker_n_masses = -1 is not allowed"):
        FourBar(rocker_n_masses=-1)
    with pytest.raises(ParameterError, match="rocker_h = 0.0 is not allowed"):
        FourBar(rocker_n_masses=3, rocker_h=0.0)


def test_the_rockers_free_decay_has_its_rayleigh_damping_ratio():
    """Rayleigh damping acts on the rocker as on the coupler: its mode k, started alone at
    rest (the crank-angle terms zeroed, the linear model: the links uncoupled), decays with
    zeta_k = alpha/(2 omega_k) + beta omega_k/2, omega_k the rocker's own lumped frequencies
    (the eigenpairs of the dense reference's S of the rocker's beam), alpha and beta those
    the coupler's ratio 0.02 sets (tests/test_steady.py, the coupler's; the same bound of
    RK4's error, (omega_k h)^4 (1 + omega_k h)/120)."""
    from flexmech.core import eom, layout
    from flexmech.core.rk4 import rk4
    from flexmech.solve.drivers import case_constants
    from flexmech.solve.linkages import linkage_of

    from .test_steady import decay_fit

    mech = FourBar(n_masses=3, rocker_n_masses=6).with_damping_ratio(0.02)
    S = reference.stiffness_per_mass(mech.rocker_beam())
    omega_sq, shapes = np.linalg.eigh(0.5 * (S + S.T))
    omega = np.sqrt(omega_sq)
    modes = 2
    steps = math.ceil(mech.cycle_time * omega[modes - 1] / 0.1)
    h = mech.cycle_time / steps
    code = linkage_of(mech).code
    table = np.empty((1, 2 * steps, eom.table_width(code)))
    eom.rigid_table(code, 0.0, math.pi / steps, linkage_of(mech).geometry(mech.as_dict()), table[0])
    frozen = table[0, 0].copy()
    table[:] = 0.0  # the linkage at rest at theta2 = 0: only its angles remain
    table[..., 9:] = frozen[9:]
    n = mech.n_coordinates
    v0 = np.zeros((n, modes))
    v0[3:, :] = 1e-3 * mech.L3 * shapes[:, :modes]
    p = np.repeat(case_constants(mech), modes, axis=0)
    V, VD = np.zeros((2, 2 * steps + 1, n, modes))
    status, stop = np.zeros((2, modes), np.int64)
    args = (v0, np.zeros((n, modes)), steps, 2 * steps, 1, V, VD, status, stop)
    rk4(
        code,
        p,
        table,
        np.zeros(modes, np.int64),
        layout.MODEL_LINEAR,
        *args,
        np.zeros((modes, layout.N_SUMMARY)),
    )
    assert (status == layout.OK).all()
    assert np.abs(V[:, :3]).max() == 0.0  # the coupler stays at rest
    for k in range(modes):
        zeta = mech.rayleigh_alpha / (2 * omega[k]) + mech.rayleigh_beta * omega[k] / 2
        q = V[:, 3:, k] @ shapes[:, k]
        stride = max(1, round(0.6 / (omega[k] * h)))
        zeta_measured, omega_measured = decay_fit(q[::stride], stride * h)
        eps = (omega[k] * h) ** 4 * (1 + omega[k] * h) / 120
        assert abs(zeta_measured - zeta) <= eps, (k + 1, zeta_measured, zeta)
        assert abs(omega_measured / omega[k] - 1) <= eps


@pytest.mark.parametrize("rocker_n_masses", [0, 4])
def test_shooting_finds_the_four_bars_steady_state(rocker_n_masses):
    """The damped four-bar's periodic state by Newton shooting equals the one integration
    from rest settles to (``shooting.settled``, the brute force, to 1e-9 of the last two
    revolutions): the rigid rocker's and the elastic one's (periodic in every coordinate)."""
    from flexmech.solve import shooting
    from flexmech.solve.drivers import midpoint, run_case
    from flexmech.solve.settings import Settings

    mech = FourBar(n_masses=5, rocker_n_masses=rocker_n_masses).with_damping_ratio(0.05)
    v0, vd0, residuals = shooting.shoot(mech)
    assert residuals[-1] <= 1e-10
    run = run_case(mech, Settings(cycles=1.0), v0, vd0)
    scale = np.abs(run.V).max()
    assert np.abs(run.V[-1] - v0).max() <= 1e-9 * scale  # y(T) = y(0)
    settled, revolutions = shooting.settled(mech)
    shot = midpoint(run.V[:, :5])
    assert revolutions > 5
    assert np.abs(shot - settled).max() <= 1e-7 * np.abs(settled).max()


@pytest.mark.parametrize("n3", [3, 0])
def test_a_sweep_block_of_elastic_rockers_is_each_case_on_its_own(n3):
    """Six four-bars of different rockers (L4/L3, so their constants, their rocker rows and
    their crank-angle tables) in one lockstep block of a sweep: each case's summary equals
    the peaks of its own single-case run (``run_case``, every step stored), both links'
    (a rigid coupler, n3 = 0: the rocker's alone) and the force at O4, to rounding: a
    block case sees its own rocker's rows."""
    from flexmech.io.case import case_or_failure
    from flexmech.solve.settings import Settings

    steps = 600
    sweep = Sweep(
        "s",
        axes={"omega2": [40.0, 70.0], "rocker_ratio": [0.8, 0.9, 1.1]},
        mechanism={"rocker_n_masses": 5, "n_masses": n3},
        steps_per_cycle=steps,
        linkage="four-bar",
    )
    ds = run_summary(sweep, 0, sweep.n_cases)
    assert (ds["status"] == 0).all()
    assert ds["peak_rocker_midpoint_deflection"].min() > 1e-4  # the rocker bends
    for i in range(sweep.n_cases):
        values = {k: float(ds[k][i]) for k in ("omega2", "rocker_ratio")}
        mech = sweep.mechanism_of(values)
        one = case_or_failure(mech, Settings(steps_per_cycle=steps, samples_per_cycle=steps))
        last = one.isel(crank_angle=slice(steps, -1))  # the RMS window: the starts of revolution 2
        expected = {
            "peak_rocker_midpoint_deflection": abs(one["rocker_midpoint_deflection"]).max(),
            "rms_rocker_midpoint_deflection": np.sqrt(
                (last["rocker_midpoint_deflection"] ** 2).mean()
            ),
            "peak_rocker_bending_stress": abs(one["rocker_bending_stress"]).max(),
            "peak_joint_force_O4": np.hypot(
                one["rocker_force_O4_axial"], one["rocker_force_O4_transverse"]
            ).max(),
        }
        if n3:
            expected["peak_midpoint_deflection"] = abs(one["midpoint_deflection"]).max()
            mid = last["midpoint_deflection"]
            expected["rms_midpoint_deflection"] = np.sqrt((mid**2).mean())
        else:
            assert "peak_midpoint_deflection" not in ds
        forces = {"A": "joint_force_A", "B": "joint_force_B"}
        for pin, name in forces.items():
            magnitude = np.hypot(one[f"{name}_axial"], one[f"{name}_transverse"])
            expected[f"peak_joint_force_{pin}"] = magnitude.max()
        for name, value in expected.items():
            assert float(ds[name][i]) == pytest.approx(float(value), rel=1e-12), (i, name)
        peak = abs(one["rocker_bending_stress"]).max("crank_angle").argmax("rocker_station")
        assert float(ds["peak_rocker_bending_stress_x"][i]) == pytest.approx(
            float(one["rocker_x"][peak])
        )
        # The pinned-pinned rocker's first frequency, pi^2 sqrt(E I4/(rho A4 L4^4)).
        L4 = mech.rocker_ratio * mech.L3
        omega14 = math.pi**2 * math.sqrt(mech.E * mech.h**2 / 12 / (mech.rho * L4**4))
        assert float(ds["rocker_first_natural_frequency"][i]) == pytest.approx(omega14)


def test_the_sweep_command_takes_the_rocker_masses(tmp_path, monkeypatch):
    """``flexmech sweep --linkage four-bar --rocker-masses N``: the rocker's summary measures
    in the file; 0 is the rigid rocker, whose summary has none; -1 is refused in one line
    (status 2). The cluster is replaced by the in-process run it distributes."""
    from flexmech.cli import main
    from flexmech.io.storage import read_dataset, write_dataset
    from flexmech.studies import distributed

    def run(sw, out, **_):
        ds = chunk_summary(sw, 0)  # one chunk: every case
        write_dataset(ds, out)
        return ds

    monkeypatch.setattr(distributed, "run", run)
    args = ["sweep", "--linkage", "four-bar", "--omega2", "40", "--n-masses", "3"]
    for n4, rocker in (("3", True), ("0", False)):
        out = tmp_path / f"s{n4}.nc"
        assert main([*args, "--rocker-masses", n4, "--cycles", "0.1", "-o", str(out)]) == 0
        ds = read_dataset(out)
        assert ("peak_rocker_midpoint_deflection" in ds) == rocker
        assert float(ds["peak_midpoint_deflection"][0]) > 0
    assert main([*args, "--rocker-masses", "-1", "-o", str(tmp_path / "x.nc")]) == 2
    sc = ["sweep", "--omega2", "40", "--rocker-masses", "3", "-o", str(tmp_path / "y.nc")]
    assert main(sc) == 2  # the slider-crank's sweep: the option is the four-bar's
    # --model: the foreshortening model's sweep (both chords shorten) is its own, and the
    # file says which ran; a rigid coupler is refused with it.
    out = tmp_path / "f.nc"
    fore = [*args, "--rocker-masses", "3", "--cycles", "0.1", "--model", "foreshortening"]
    assert main([*fore, "-o", str(out)]) == 0
    thesis = read_dataset(tmp_path / "s3.nc")["peak_midpoint_deflection"].values
    got = read_dataset(out)
    assert '"model": "foreshortening"' in got.attrs["sweep"]
    assert got["peak_midpoint_deflection"].values != pytest.approx(thesis, rel=1e-6)
    assert main([*fore, "--n-masses", "0", "-o", str(tmp_path / "z.nc")]) == 2


def test_blocks_of_mixed_links_and_full_blocks_are_each_case_on_its_own():
    """140 cases, two coupler n (so two groups of 70: a full block of 64 and one of 6,
    interleaved in the sweep's order): each case's summary equals that of a sweep of it
    alone (a block of one), to rounding."""
    common = dict(mechanism={"rocker_n_masses": 3}, steps_per_cycle=400, cycles=0.25)
    speeds = np.linspace(30.0, 60.0, 70)
    sweep = Sweep("s", axes={"omega2": speeds, "n_masses": [2, 3]}, linkage="four-bar", **common)
    ds = run_summary(sweep, 0, sweep.n_cases)
    for i in range(sweep.n_cases):
        values = {k: [float(ds[k][i])] for k in ("omega2", "n_masses")}
        one = run_summary(Sweep("one", axes=values, linkage="four-bar", **common), 0, 1)
        assert int(ds["status"][i]) == 0
        for name in one.data_vars:
            if name != "failure_crank_angle":  # NaN for a case that ran to its end
                assert float(ds[name][i]) == pytest.approx(float(one[name][0]), rel=1e-12)
