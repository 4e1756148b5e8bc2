"""The four-bar with an elastic coupler and a rigid rocker (``flexmech.core.four_bar``,
``flexmech.model.four_bar``): kinematics against finite differences and the loop, both
branches; Grashof's classes of known linkages; the geometry's rule; the slider-crank as
its limit; the kernel against the dense reference, which solves the linkage on its own."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import flexmech
from flexmech.core import eom, layout
from flexmech.core.four_bar.kinematics import angles, rates, rigid_terms
from flexmech.core.rk4 import rk4
from flexmech.core.slider_crank.coupler import rigid_terms as slider_crank_terms
from flexmech.errors import ParameterError
from flexmech.model.four_bar import BRANCHES, FourBar, full_rotation_problem, grashof_class
from flexmech.solve import drivers
from flexmech.solve.linkages import FOUR_BAR
from flexmech.verification import reference

from .test_lumped import highest_frequency, modal_state


@st.composite
def lengths(draw):
    """L1, L2, L4 over L3 of a crank-rocker or a double-crank, kept away from its toggles:
    L1 + L2 <= L3 + L4 - 0.15 and |L1 - L2| >= |L3 - L4| + 0.15. Drawn inside that set
    (not filtered into it): the shorter of crank and ground, s, in [0.05, min(1, L4) -
    0.15], the other in [s + |1 - L4| + 0.15, 1 + L4 - 0.15 - s], an interval that this
    bound on s keeps non-empty; a double-crank (the ground shortest) keeps its crank below
    L3, as Mechanism's length_ratio must be."""
    L4 = draw(st.floats(0.3, 2.0))
    s = draw(st.floats(0.05, min(1.0, L4) - 0.15))
    lo, hi = s + abs(1.0 - L4) + 0.15, 1.0 + L4 - 0.15 - s
    hi = max(hi, lo)  # at the bound on s they are equal, but for rounding
    if hi <= 0.95 and draw(st.booleans()):
        return s, draw(st.floats(lo, hi)), L4  # double-crank: L1 = s
    return draw(st.floats(lo, hi)), s, L4  # crank-rocker: L2 = s


branches = st.sampled_from(sorted(BRANCHES))


def closed(theta2, L1, L2, L4, branch):
    th3, th4 = angles(theta2, L1, L2, 1.0, L4, BRANCHES[branch])
    return th3, th4


@settings(max_examples=80, deadline=None)
@given(theta2=st.floats(0.0, 2 * math.pi), lengths=lengths(), branch=branches)
def test_the_loop_closes_on_the_branch_asked_for(theta2, lengths, branch):
    L1, L2, L4 = lengths
    th3, th4 = closed(theta2, L1, L2, L4, branch)
    A = L2 * np.array([math.cos(theta2), math.sin(theta2)])
    B = A + np.array([math.cos(th3), math.sin(th3)])
    assert np.allclose(B, [L1 + L4 * math.cos(th4), L4 * math.sin(th4)], atol=1e-13)
    D = np.array([L1, 0.0]) - A  # open: B to the left of the line from A to O4
    side = D[0] * (B - A)[1] - D[1] * (B - A)[0]
    assert math.copysign(1.0, side) == BRANCHES[branch]


@settings(max_examples=80, deadline=None)
@given(theta2=st.floats(0.0, 2 * math.pi), lengths=lengths(), branch=branches)
def test_rates_are_the_central_differences_of_the_angles(theta2, lengths, branch):
    L1, L2, L4 = lengths
    w, h = 40.0, 1e-5
    th3, th4 = closed(theta2, L1, L2, L4, branch)
    om3, om4, al3, al4 = rates(theta2, th3, th4, L2, 1.0, L4, w)
    (a3, a4), (c3, c4) = (closed(theta2 + k * h, L1, L2, L4, branch) for k in (-1, 1))

    def wrap(x):
        return (x + math.pi) % (2 * math.pi) - math.pi

    # d/dt = omega2 d/dtheta2; second differences carry rounding ~ eps/h^2.
    assert om3 == pytest.approx(w * wrap(c3 - a3) / (2 * h), rel=1e-6, abs=1e-6 * w)
    assert om4 == pytest.approx(w * wrap(c4 - a4) / (2 * h), rel=1e-6, abs=1e-6 * w)
    d3 = (wrap(c3 - th3) - wrap(th3 - a3)) / h**2
    d4 = (wrap(c4 - th4) - wrap(th4 - a4)) / h**2
    assert al3 == pytest.approx(w * w * d3, rel=1e-3, abs=1e-3 * w * w)
    assert al4 == pytest.approx(w * w * d4, rel=1e-3, abs=1e-3 * w * w)


@pytest.mark.parametrize(
    "L1, L2, L3, L4, kind",
    [
        # s + l against p + q, the shortest link named (hand-checked):
        (7.0, 2.0, 6.0, 5.0, "crank-rocker"),  # 2 + 7 < 6 + 5, the crank shortest
        (2.0, 7.0, 6.0, 5.0, "double-crank"),  # the ground shortest
        (7.0, 5.0, 2.0, 6.0, "double-rocker"),  # the coupler shortest
        (7.0, 6.0, 5.0, 2.0, "double-rocker"),  # the rocker shortest
        (7.0, 4.0, 5.0, 6.0, "change-point"),  # 4 + 7 = 5 + 6
        (7.0, 4.5, 5.0, 6.0, "triple-rocker"),  # 4.5 + 7 > 5 + 6
    ],
)
def test_grashof_classes_of_known_linkages(L1, L2, L3, L4, kind):
    assert grashof_class(L1, L2, L3, L4) == kind
    # The crank turns fully exactly for Grashof's crank-rockers and double-cranks.
    turns = full_rotation_problem(L1, L2, L3, L4) is None
    assert turns == (kind in ("crank-rocker", "double-crank"))


def test_a_four_bar_whose_crank_cannot_turn_is_refused_naming_class_and_angles():
    # L1 = 2, L2 = 0.5, L3 = 1, L4 = 0.9 (over L3): d = |O4 - A| reaches L3 + L4 = 1.9 where
    # 4 + 0.25 - 2 cos theta2 = 3.61, cos theta2 = 0.32: from 71.34 to 288.66 degrees.
    with pytest.raises(ParameterError) as exc:
        FourBar(length_ratio=0.5, ground_ratio=2.0, rocker_ratio=0.9)
    message = str(exc.value)
    assert "\n" not in message and "(a triple-rocker)" in message
    assert "crank angles 71.34 to 288.7 degrees" in message
    # In line at 180 degrees: L1 + L2 = L3 + L4 (a change-point).
    with pytest.raises(ParameterError, match="a toggle\\) at crank angle 180 degrees"):
        FourBar(length_ratio=0.5, ground_ratio=1.2, rocker_ratio=0.7)
    with pytest.raises(ParameterError, match="branch = 'up' is not allowed"):
        FourBar(branch="up")
    with pytest.raises(ParameterError, match="offset_ratio = 0.1 is not allowed for a four-bar"):
        FourBar(offset_ratio=0.1)
    assert FourBar().grashof == "crank-rocker"
    assert FourBar(ground_ratio=0.3, length_ratio=0.6, rocker_ratio=0.8).grashof == "double-crank"


def limit_geometry(L4):
    """A four-bar whose rocker, a point mass M4 at B (I4 = M4 L4^2), swings about O4 a
    distance L4 below the point (1, 0) of the slider's line (lengths over L3, crank 0.5):
    B's circle touches that line there, so B's path tends to the line as 1/L4. The
    four-bar's X runs from O2 to O4, turned by beta from the slider-crank's X."""
    beta = math.atan2(-L4, 1.0)
    return np.array([0.5, math.hypot(1.0, L4), L4, 1.0, 1.0]), beta


def test_the_four_bar_tends_to_the_slider_crank_like_one_over_the_rocker_length():
    # Every one of the seven crank-angle terms is a quantity of the coupler's own frame,
    # so the four-bar's at theta2 - beta are compared with the slider-crank's at theta2
    # (its first seven; its eighth, cos theta3, the four-bar's table has elsewhere).
    theta = np.linspace(0.0, 2 * math.pi, 73)
    slider = np.array([slider_crank_terms(t, 0.5, 0.0)[:7] for t in theta])
    errors = []
    for L4 in (10.0, 20.0, 40.0, 80.0, 160.0):
        geometry, beta = limit_geometry(L4)
        four = np.array([rigid_terms(t - beta, geometry) for t in theta])
        errors.append(np.abs(four - slider).max() / np.abs(slider).max())
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert np.all(np.abs(orders[1:] - 1.0) < 0.05), orders


def test_the_coupler_response_tends_to_the_slider_cranks_like_one_over_the_rocker_length():
    # The same limit on the coupler's midpoint history over one revolution from rest, both
    # run by the package's RK4 kernel on their own crank-angle tables.
    mech = FourBar(length_ratio=0.5)  # the crank of limit_geometry
    n, steps = mech.n_masses, 720
    p = drivers.case_constants(mech)
    status, stop = np.zeros(1, np.int64), np.zeros(1, np.int64)

    def midpoint(code, theta0, geometry):
        table = np.zeros((1, 2 * steps, eom.table_width(code)))
        eom.rigid_table(code, theta0, math.pi / steps, geometry, table[0])
        V, VD = np.zeros((steps + 1, n, 1)), np.zeros((steps + 1, n, 1))
        zero = np.zeros((n, 1))
        args = (zero, zero, steps, steps, 1, V, VD, status, stop, np.zeros((1, layout.N_SUMMARY)))
        rk4(code, p, table, np.zeros(1, np.int64), layout.MODEL_NONLINEAR, *args)
        assert status[0] == layout.OK
        return V[:, n // 2, 0]

    slider = midpoint(layout.SLIDER_CRANK, 0.0, np.array([0.5, 0.0]))
    errors = []
    for L4 in (20.0, 40.0, 80.0):
        geometry, beta = limit_geometry(L4)
        four = midpoint(layout.FOUR_BAR, -beta, geometry)
        errors.append(np.abs(four - slider).max() / np.abs(slider).max())
    order = math.log2(errors[1] / errors[2])
    # Measured: 4.75 %, 2.36 %, 1.18 % of the peak; order 1.005.
    assert errors[0] > errors[1] > errors[2] and abs(order - 1.0) < 0.1, (errors, order)


def kernel(mech, theta2, v, vd, model):
    n = mech.n_masses
    code = FOUR_BAR.code
    table = np.empty((1, 1, eom.table_width(code)))
    eom.rigid_table(code, theta2, 0.0, FOUR_BAR.geometry(mech.as_dict()), table[0])
    vdd = np.zeros((n, 1))
    work, acc, forces = eom.scratch(code, n, 1)
    state = [np.ascontiguousarray(np.asarray(q, float)[:, None]) for q in (v, vd)]
    p = drivers.case_constants(mech)
    eom.response(code, table, np.zeros(1, np.int64), 0, *state, p, model, vdd, work, acc, forces)
    return vdd[:, 0], forces[0]


@settings(max_examples=80, deadline=None)
@given(
    n=st.integers(1, 24),
    theta2=st.floats(0.0, 2 * math.pi),
    lengths=lengths(),
    branch=branches,
    inertia=st.floats(0.05, 1.0),
    mu=st.floats(0.01, 2.0),
    omega2=st.floats(1.0, 200.0),
    nonlinear=st.booleans(),
    seed=st.integers(0, 2**32 - 1),
)
def test_the_kernel_equals_the_dense_reference(
    n, theta2, lengths, branch, inertia, mu, omega2, nonlinear, seed
):
    """The slider-crank's coupler kernel on the four-bar's crank-angle table, against the
    dense reference with its own four-bar (circle intersection, 2x2 solves for the rates,
    the rocker's moment balance as a condition on F43): equal to rounding, 1e-12 of the
    largest term as in test_lumped, for the accelerations and the joint forces."""
    L1, L2, L4 = lengths
    mech = FourBar(
        n_masses=n,
        length_ratio=L2,
        ground_ratio=L1,
        rocker_ratio=L4,
        branch=branch,
        rocker_inertia_ratio=inertia,
        mass_ratio=mu,
        omega2=omega2,
    )
    v, vd = modal_state(mech, np.random.default_rng(seed))
    a_ref, f_ref = reference.accelerations(mech, theta2, v, vd, linear=not nonlinear)
    model = layout.MODEL_NONLINEAR if nonlinear else layout.MODEL_LINEAR
    a, f = kernel(mech, theta2, v, vd, model)
    # The rigid scale: the crank pin's and the rocker tip's accelerations.
    rigid = (mech.L2 + mech.L3 + mech.lengths[3]) * omega2**2
    acc_scale = highest_frequency(mech) ** 2 * np.max(np.abs(v)) + rigid
    assert np.max(np.abs(a - a_ref)) <= 1e-12 * acc_scale
    assert np.max(np.abs(f - np.array(f_ref))) <= 1e-12 * (mech.M3 + mech.M4) * acc_scale


def rigid_four_bar_forces(mech, theta2, IG):
    """Joint forces on a rigid coupler (mass M3, inertia IG about its centre) by
    Newton-Euler, in the coupler frame: F23 + F43 = M3 aG, the moments about G, and the
    rigid rocker's moment about O4, L4 e4 x (-F43) = I4 alpha4 (no gravity)."""
    L1, L2, L3, L4 = mech.lengths
    w = mech.omega2
    th3, th4 = angles(theta2, L1, L2, L3, L4, BRANCHES[mech.branch])
    om3, om4, al3, al4 = rates(theta2, th3, th4, L2, L3, L4, w)
    e3 = np.array([math.cos(th3), math.sin(th3)])
    n3 = np.array([-e3[1], e3[0]])
    e4 = np.array([math.cos(th4), math.sin(th4)])
    aA = -L2 * w * w * np.array([math.cos(theta2), math.sin(theta2)])
    aG = aA + 0.5 * L3 * (al3 * n3 - om3 * om3 * e3)
    rA, rB = -0.5 * L3 * e3, 0.5 * L3 * e3  # from G

    def cross(r):  # r x F = [-r_y, r_x] . F
        return np.array([-r[1], r[0]])

    # Unknowns (F23_X, F23_Y, F43_X, F43_Y).
    A = np.array(
        [
            [1.0, 0.0, 1.0, 0.0],
            [0.0, 1.0, 0.0, 1.0],
            [*cross(rA), *cross(rB)],
            [0.0, 0.0, *(-L4 * cross(e4))],
        ]
    )
    b = np.array([mech.M3 * aG[0], mech.M3 * aG[1], IG * al3, mech.I4 * al4])
    F23, F43 = np.split(np.linalg.solve(A, b), 2)
    return np.array([F23 @ e3, F23 @ n3, F43 @ e3, F43 @ n3])


def test_a_stiff_coupler_carries_the_rigid_linkages_newton_euler_forces():
    # As tests/test_limits.py for the slider-crank: E x 1e6 leaves the rigid linkage, whose
    # joint forces are those of Newton-Euler on the rigid coupler and rocker, solved here
    # as a linear system (the lumped bar's inertia, M3 L3^2 (1 - 1/n^2)/12).
    from flexmech.io.case import JOINT_FORCES

    with pytest.warns(flexmech.FlexmechWarning, match="does not resolve the first mode"):
        stiff = flexmech.simulate(
            linkage="four-bar", E=6.9e16, cycles=1, integrator="generalized-alpha", rho_inf=0.5
        )
    mech = FourBar()
    n = mech.n_masses
    IG = mech.M3 * mech.L3**2 * (1 - 1 / n**2) / 12
    theta = np.radians(stiff["crank_angle"].values)
    rigid = np.array([rigid_four_bar_forces(mech, t, IG) for t in theta])
    got = np.stack([stiff[k].values for k in JOINT_FORCES], axis=1)
    scale = np.abs(rigid).max()
    # Unlike the in-line slider-crank's, the rigid transverse forces at theta2 = 0 are not
    # zero: the coupler, undeformed at rest at the start, takes them up through a stiff
    # transient that generalized-alpha (rho_inf 0.5, 12 steps a sample) damps out within
    # 3 samples (measured: 0.21, 1.3e-3, 4.6e-5 of the scale at samples 0, 1, 2). From
    # there on: the deviation of order v/L3 ~ 1e-8, as the slider-crank's.
    assert np.abs(got - rigid)[5:].max() / scale < 1e-6
    flexible = flexmech.simulate(linkage="four-bar", cycles=1)
    flex = np.stack([flexible[k].values for k in JOINT_FORCES], axis=1)
    assert np.abs(flex - rigid).max() / scale > 1e-2  # the elastic coupler does differ


def test_simulate_and_the_command_line_run_the_four_bar(tmp_path, capsys):
    from flexmech.cli import main
    from flexmech.io.storage import read_dataset

    ds = flexmech.simulate(linkage="four-bar", cycles=0.5, ground_ratio=1.3, rocker_ratio=1.0)
    assert ds.attrs["linkage"] == "four-bar" and ds.attrs["branch"] == "open"
    assert float(ds["ground_length"]) == pytest.approx(1.3 * 0.3048)
    assert float(ds["rocker_inertia"]) == pytest.approx(FourBar(rocker_ratio=1.0).I4)
    assert "by the rocker at B" in ds["joint_force_B_axial"].attrs["long_name"]
    assert "slider_offset" not in ds
    out = tmp_path / "fb.nc"
    args = ["simulate", "--linkage", "four-bar", "--ground-ratio", "1.3", "--rocker-ratio", "1"]
    assert main([*args, "--cycles", "0.5", "-o", str(out)]) == 0
    got = read_dataset(out)
    assert np.array_equal(got["midpoint_deflection"].values, ds["midpoint_deflection"].values)
    capsys.readouterr()
    # The foreshortening model shortens an elastic coupler's chord, and an elastic rocker's
    # beside it; a rigid coupler is refused, in one line.
    elastic = [*args, "--rocker-masses", "3", "--model", "foreshortening", "--cycles", "0.1"]
    assert main([*elastic, "-o", str(tmp_path / "y.nc")]) == 0
    assert read_dataset(tmp_path / "y.nc").attrs["model"] == "foreshortening"
    capsys.readouterr()
    assert main([*elastic, "--n-masses", "0", "-o", str(tmp_path / "x.nc")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "not allowed with a rigid coupler" in err
    assert not (tmp_path / "x.nc").exists()
    with pytest.raises(ParameterError, match="linkage = 'six-bar' is not allowed"):
        flexmech.simulate(linkage="six-bar")
    with pytest.raises(ParameterError, match="ground_ratio is the four-bar's: give linkage"):
        flexmech.simulate(ground_ratio=1.2)  # the slider-crank has no ground link


def test_a_four_bar_sweep_gives_each_case_its_one_case_run():
    from flexmech.studies import sweep

    sw = sweep.Sweep(
        "fb",
        axes={"omega2": [40.0, 50.0], "ground_ratio": [1.1, 1.3], "rocker_ratio": [0.9, 1.1]},
        linkage="four-bar",
        mechanism={"branch": "crossed"},
        cycles=1.0,
    )
    ds = sweep.run_summary(sw, 0, sw.n_cases)
    assert list(ds.coords) == ["omega2", "ground_ratio", "rocker_ratio", "case"]
    attrs = sweep.sweep_attributes(sw)
    assert attrs["linkage"] == "four-bar" and "four-bar" in attrs["title"]
    for i in (0, 5, 7):
        c = ds.isel(case=i)
        steps = int(c["steps_per_cycle"])
        one = flexmech.simulate(
            linkage="four-bar",
            branch="crossed",
            omega2=float(c["omega2"]),
            ground_ratio=float(c["ground_ratio"]),
            rocker_ratio=float(c["rocker_ratio"]),
            cycles=1.0,
            steps_per_cycle=steps,
            samples_per_cycle=steps,
        )
        peak = np.abs(one["midpoint_deflection"].values).max()
        assert float(c["peak_midpoint_deflection"]) == pytest.approx(peak, rel=1e-12)


def test_a_four_bar_sweep_is_refused_where_a_combination_cannot_turn():
    from flexmech.studies import sweep
    from flexmech.studies.config import validate_config

    from .test_workflow import reduced_config

    # Each value is a crank-rocker with the others at their defaults (L1 = 1.2, L4 = 0.9);
    # L1 = 1.5 with L4 = 0.6 is not: L1 + L2 = 1.8 > L3 + L4 = 1.6, so coupler and rocker
    # cannot reach each other about theta2 = 180 degrees.
    with pytest.raises(ParameterError, match="L1/L3 = 1.5, L2/L3 = 0.3, L4/L3 = 0.6"):
        sweep.Sweep(
            "x", axes={"ground_ratio": [1.2, 1.5], "rocker_ratio": [0.9, 0.6]}, linkage="four-bar"
        )
    with pytest.raises(ParameterError, match="axis 'ground_ratio' is not allowed for the slider"):
        sweep.Sweep("x", axes={"ground_ratio": [1.2]})
    config = reduced_config()
    config["sweeps"] = {"fb": {"linkage": "four-bar", "parameters": {"rocker_ratio": [0.9, 1.1]}}}
    validate_config(config)
    assert config["sweeps"]["fb"]["branch"] == "open"  # the schema's default
    config["sweeps"]["fb"]["integration"]["model"] = "foreshortening"
    validate_config(config)  # a rigid rocker: the foreshortening model's loop
    config["sweeps"]["fb"]["rocker_n_masses"] = 3
    validate_config(config)  # both chords shorten
    config["sweeps"]["fb"]["parameters"]["n_masses"] = [0]
    with pytest.raises(
        ParameterError,
        match="config key sweeps.fb: model = 'foreshortening' is not allowed with a rigid",
    ):
        validate_config(config)


def test_a_four_bar_stability_chart_runs_its_points_and_refuses_the_sliders_keys():
    from flexmech.solve.floquet import largest_modulus
    from flexmech.studies.config import validate_config
    from flexmech.studies.stability import chart

    from .test_workflow import reduced_config

    spec = {
        "speed_ratio": [0.1, 0.3],
        "length_ratio": [0.3],
        "mass_ratio": [0.25],
        "n_masses": 3,
        "linkage": "four-bar",
        "rocker_ratio": 1.0,
        "branch": "crossed",
    }
    mechanism = {"L3": 0.3048, "E": 6.9e10, "rho": 2770.0, "b": 0.0254, "h": 0.00206}
    ds = chart("fb", spec, mechanism)
    assert ds.attrs["linkage"] == "four-bar" and ds.attrs["branch"] == "crossed"
    # Each point is the monodromy of its own four-bar.
    point = FourBar(**mechanism, n_masses=3, length_ratio=0.3, rocker_ratio=1.0, branch="crossed")
    point = point.replace(omega2=0.3 * point.omega1)
    assert float(ds["largest_floquet_modulus"][1, 0, 0]) == largest_modulus(point)
    config = reduced_config()
    config["stability_charts"] = {"fb": {"speed_ratio": [0.1], "linkage": "four-bar"}}
    validate_config(config)
    config["stability_charts"]["fb"]["axial_load"] = [0.1]
    with pytest.raises(ParameterError, match="config key stability_charts.fb: axial_load is not"):
        validate_config(config)
    config["stability_charts"] = {"sc": {"speed_ratio": [0.1], "rocker_ratio": 1.0}}
    with pytest.raises(ParameterError, match="rocker_ratio is not allowed for the slider-crank"):
        validate_config(config)


def test_the_four_bars_floquet_multipliers_tend_to_the_slider_cranks():
    # The limit of test_the_four_bar_tends_to_the_slider_crank_..., on the monodromy of the
    # linearised equations (flexmech.solve.floquet; its eigenvalues do not depend on where
    # the revolution starts, so the frames' crank-angle origins may differ). At
    # omega2/omega1 = 0.7 the slider-crank's coupler (n = 3) is parametrically unstable,
    # largest modulus 30.397; the point-mass rocker of length L4 gives it back with an
    # observed order of 2.00 in 1/L4 (differences 0.0421, 0.0105, 0.0026 at L4/L3 = 20,
    # 40, 80), and at 0.3 both are stable (modulus 1 to rounding).
    from flexmech.solve.floquet import largest_modulus

    def at(mech, ratio):
        return largest_modulus(mech.replace(omega2=ratio * mech.omega1))

    slider = flexmech.Mechanism(n_masses=3, length_ratio=0.5)
    gaps = []
    for L4 in (20.0, 40.0, 80.0):
        geometry, _ = limit_geometry(L4)
        four = FourBar(
            n_masses=3,
            length_ratio=0.5,
            ground_ratio=float(geometry[1]),
            rocker_ratio=L4,
            rocker_inertia_ratio=1.0,
        )
        gaps.append(abs(at(four, 0.7) - at(slider, 0.7)))
        assert at(four, 0.3) == pytest.approx(1.0, abs=1e-9)
    assert at(slider, 0.7) > 10.0
    orders = np.log2(np.array(gaps[:-1]) / np.array(gaps[1:]))
    assert np.all(np.abs(orders - 2.0) < 0.1), (gaps, orders)
