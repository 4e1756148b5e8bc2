"""The O(n) kernel of the foreshortening model (``core/slider_crank/foreshortening.py``):
against its dense reference (``verification/foreshortening.py``), against the thesis kernel
at rest, and through both integrators, a batch and the dataset."""

import functools
import math

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

import flexmech
from flexmech import Mechanism, Settings
from flexmech.core import eom
from flexmech.model import FourBar
from flexmech.model.lumped import highest_frequency, stations
from flexmech.solve import batch, drivers, shooting
from flexmech.solve.linkages import SLIDER_CRANK, linkage_of
from flexmech.solve.settings import model_code
from flexmech.verification import foreshortening as fs


def kernel(mech, theta2, v, vd, model="foreshortening"):
    """Accelerations [m/s^2], joint forces [N] and bending moments [N m] of the kernel."""
    n, linkage = mech.n_masses, linkage_of(mech)
    code = linkage.code
    table = np.empty((1, 1, eom.table_width(code)))
    eom.rigid_table(code, theta2, 0.0, linkage.geometry(mech.as_dict()), table[0])
    vdd, moments = np.zeros((n, 1)), np.zeros((n, 1))
    work, acc, forces = eom.scratch(code, n, 1)
    p = drivers.case_constants(mech)
    state = [np.ascontiguousarray(np.asarray(q, float)[:, None]) for q in (v, vd)]
    tab = np.zeros(1, np.int64)
    eom.response(code, table, tab, 0, *state, p, model_code(model), vdd, work, acc, forces)
    eom.moments(code, work, p, acc, moments)
    return vdd[:, 0], forces[0], moments[:, 0]


def vibrating_state(mech, rng, kind):
    """The first three sine modes with random amplitudes up to 1 % of L3 (3 mm on the
    thesis coupler), falling as 1/k^2, each moving at its own pinned-beam frequency, plus
    1e-4 of that at every station; ``kind`` zeroes the deflections or the rates."""
    k = np.arange(1, 4)
    shapes = np.sin(np.outer(stations(mech.n_masses, mech.L3) / mech.L3, np.pi * k))
    scale = 0.01 * mech.L3 / k**2
    v = shapes @ (scale * rng.uniform(-1, 1, 3))
    vd = shapes @ (scale * mech.omega1 * k**2 * rng.uniform(-1, 1, 3))
    v += 1e-4 * np.abs(v).max() * rng.normal(size=v.size)
    vd += 1e-4 * np.abs(vd).max() * rng.normal(size=vd.size)
    if kind == "rates only":
        v[:] = 0.0
    if kind == "deflections only":
        vd[:] = 0.0
    return v, vd


def rate_term(mech, vd):
    """sum_k h_k (ds_k/dt)^2 over the n + 1 segments [m/s^2]: d2delta/dt2 at v = 0."""
    nodes = np.concatenate([[0.0], stations(mech.n_masses, mech.L3), [mech.L3]])
    h = np.diff(nodes)
    sd = np.diff(np.concatenate([[0.0], vd, [0.0]])) / h
    return float(np.sum(h * sd * sd))


@settings(max_examples=80, deadline=None)
@given(
    n=st.integers(1, 40),
    theta2=st.floats(0.0, 2 * math.pi),
    lam=st.floats(0.05, 0.9),
    mu=st.floats(0.01, 2.0),
    omega2=st.floats(1.0, 200.0),
    kind=st.sampled_from(["both", "both", "rates only", "deflections only"]),
    seed=st.integers(0, 2**32 - 1),
    reach=st.one_of(st.just(0.0), st.floats(-0.95, 0.95)),
)
@example(n=1, theta2=0.7, lam=0.5, mu=0.25, omega2=50.0, kind="both", seed=1, reach=0.0)
@example(n=2, theta2=2.0, lam=0.9, mu=2.0, omega2=200.0, kind="both", seed=2, reach=0.0)
@example(n=40, theta2=4.0, lam=0.5, mu=0.25, omega2=150.0, kind="rates only", seed=3, reach=0.0)
@example(n=9, theta2=4.5, lam=0.3, mu=0.25, omega2=50.0, kind="both", seed=4, reach=0.9)
@example(n=9, theta2=1.5, lam=0.3, mu=0.25, omega2=50.0, kind="both", seed=5, reach=-0.9)
def test_kernel_equals_the_dense_reference(n, theta2, lam, mu, omega2, kind, seed, reach):
    """The O(n) march and the dense solve of the same affine residual agree to rounding:
    1e-12 of the largest term in the balance, the bending acceleration omega_max^2 |v|, the
    rigid-body (L2 + L3) omega2^2 (as in test_lumped) or the foreshortening term
    sum h (ds/dt)^2 of d2delta/dt2, for the accelerations and the joint forces (those of
    the reference's residual at its solution). Observed over 400 random cases: below 1e-13
    (accelerations) and 2e-15 (forces); where above 2e-14, the kernel's solution has the
    smaller residual in the reference's own equations. "rates only" (v = 0, dv != 0)
    leaves that sum alone of the foreshortening terms. In-line, and with the slider's line
    offset (reach: e/L3 over its range 0.95 - lam; the reference closes its own loop,
    L2 sin theta2 + c sin theta3 = e)."""
    offset = reach * max(0.0, 0.95 - lam)
    mech = Mechanism(
        n_masses=n, length_ratio=lam, offset_ratio=offset, mass_ratio=mu, omega2=omega2
    )
    v, vd = vibrating_state(mech, np.random.default_rng(seed), kind)
    a_ref = fs.accelerations(mech, theta2, v, vd, foreshortening=True)
    _, f_ref = fs.residual(mech, theta2, v, vd, a_ref[:, None], True, forces=True)
    a, f, _ = kernel(mech, theta2, v, vd)
    acc_scale = (
        highest_frequency(mech) ** 2 * np.max(np.abs(v))
        + (mech.L2 + mech.L3) * omega2**2
        + rate_term(mech, vd)
    )
    assert np.max(np.abs(a - a_ref)) <= 1e-12 * acc_scale
    f_ref = np.array([q[0] for q in f_ref])
    assert np.max(np.abs(f - f_ref)) <= 1e-12 * (mech.M3 + mech.M4) * acc_scale


@pytest.mark.parametrize("n", [1, 2, 9, 40])
def test_the_foreshortening_terms_are_there(n):
    # The kernel is not the thesis model in disguise: on a vibrating state the two differ
    # by 1e4 times the tolerance of the test above, and more.
    mech = Mechanism(n_masses=n)
    v, vd = vibrating_state(mech, np.random.default_rng(n), "both")
    a, _, _ = kernel(mech, 1.0, v, vd)
    thesis, _, _ = kernel(mech, 1.0, v, vd, "nonlinear")
    acc_scale = (
        highest_frequency(mech) ** 2 * np.max(np.abs(v))
        + (mech.L2 + mech.L3) * mech.omega2**2
        + rate_term(mech, vd)
    )
    assert np.max(np.abs(a - thesis)) > 1e4 * 1e-12 * acc_scale


@pytest.mark.parametrize("n", [1, 2, 5, 9, 31])
@pytest.mark.parametrize("damped", [False, True])
@pytest.mark.parametrize("linkage", ["slider-crank", "four-bar open", "four-bar crossed"])
def test_at_rest_it_is_the_thesis_kernel_bit_for_bit(n, damped, linkage):
    # With v = dv = 0 the chord is L3, u = du = 0, d2delta/dt2 = sum h (s ds2 + ds^2) = 0:
    # the kernel writes its crank-angle terms as the rigid ones plus corrections that
    # vanish exactly (each linkage's loop: the slider's line, the rocker's circle), so
    # every number is the thesis kernel's.
    if linkage == "slider-crank":
        mech = Mechanism(n_masses=n, length_ratio=0.4, mass_ratio=0.7, omega2=120.0)
    else:
        mech = FourBar(
            n_masses=n, length_ratio=0.4, mass_ratio=0.7, omega2=120.0, branch=linkage[9:]
        )
    if damped:
        mech = mech.with_damping_ratio(0.05)
    zero = np.zeros(n)
    for theta2 in np.linspace(0.0, 2 * math.pi, 13):
        ours = kernel(mech, theta2, zero, zero)
        thesis = kernel(mech, theta2, zero, zero, "nonlinear")
        for q, r in zip(ours, thesis):  # equal numbers (a zero force may differ in sign)
            assert np.array_equal(q, r)


def test_its_bending_moments_and_damping_are_those_of_the_thesis_kernel():
    # The same curvature EI (K v)_i on the material spacing (coupler.bending_moments reads
    # the same scratch rows), and the same Rayleigh term -(alpha + beta S) dv, subtracted
    # after the undamped solve by the one shared function.
    mech = Mechanism(n_masses=11, omega2=80.0)
    damped = mech.with_damping_ratio(0.1)
    v, vd = vibrating_state(mech, np.random.default_rng(5), "both")
    a, _, moments = kernel(mech, 2.0, v, vd)
    a_damped, _, _ = kernel(damped, 2.0, v, vd)
    thesis, _, thesis_moments = kernel(mech, 2.0, v, vd, "nonlinear")
    thesis_damped, _, _ = kernel(damped, 2.0, v, vd, "nonlinear")
    assert moments.tobytes() == thesis_moments.tobytes()
    damping = thesis_damped - thesis
    assert np.max(np.abs(a_damped - a - damping)) <= 1e-12 * np.max(np.abs(a))


#: The linkages of the foreshortening model: the slider's line, the rigid rocker's circle,
#: the elastic rocker (whose chord shortens too).
LINKAGES = {
    "slider-crank": {"linkage": "slider-crank"},
    "four-bar": {"linkage": "four-bar"},
    "four-bar, elastic rocker": {"linkage": "four-bar", "rocker_n_masses": 4},
}


def final_state(integrator, steps, model="foreshortening", linkage="slider-crank"):
    ds = flexmech.simulate(
        **LINKAGES[linkage],
        n_masses=5,
        cycles=0.5,
        integrator=integrator,
        steps_per_cycle=steps,
        samples_per_cycle=4,
        model=model,
    )
    assert ds.attrs["model"] == model
    return ds["deflection"].values[-1]


@pytest.mark.parametrize("linkage", LINKAGES)
def test_rk4_and_generalized_alpha_agree_to_their_step_error(linkage):
    # Generalized-alpha iterates on the thesis model's matrix at rest (the foreshortening
    # terms are second order in v): it converges (no SolverError) and meets RK4 within
    # the two step errors, by Richardson (orders 4 and 2).
    rk4 = [final_state("rk4", s, linkage=linkage) for s in (1440, 2880)]
    ga = [final_state("generalized-alpha", s, linkage=linkage) for s in (2880, 5760)]
    rk4_error = np.max(np.abs(rk4[0] - rk4[1])) / 15
    ga_error = np.max(np.abs(ga[0] - ga[1])) / 3
    gap = np.max(np.abs(rk4[1] - ga[1]))
    assert gap <= 2 * (rk4_error + ga_error)
    # ... and the model it ran is the foreshortening one, not the thesis model.
    thesis = final_state("rk4", 2880, model="nonlinear", linkage=linkage)
    assert np.max(np.abs(thesis - rk4[1])) > 10 * gap


def test_a_batch_runs_the_model_it_is_given():
    # The summary-only block kernel (batch.summaries, as a sweep calls it) against the
    # stored history of one case at the same step: the peak |midpoint| over every step.
    mech = Mechanism(n_masses=7)
    steps = 720
    settings_ = Settings(cycles=0.5, steps_per_cycle=steps, samples_per_cycle=steps)
    for model in ("foreshortening", "nonlinear"):
        run = drivers.run_case(mech, Settings(**{**settings_.as_dict(), "model": model}))
        _, _, summary = batch.summaries(
            drivers.case_constants(mech),
            np.array([7]),
            SLIDER_CRANK.geometry(mech.as_dict())[None],
            np.array([steps]),
            model_code(model),
            0.5,
        )
        assert summary[0, 0] == np.abs(drivers.midpoint(run.V)).max()


def test_the_model_is_a_setting():
    assert Settings(model="foreshortening").model == "foreshortening"
    with pytest.raises(flexmech.ParameterError, match="foreshortening"):
        Settings(model="inextensible")


@pytest.mark.parametrize("linkage", LINKAGES)
def test_a_sweep_runs_the_foreshortening_model(linkage):
    # A sweep (its lockstep summary kernel) against simulate of the same cases, same step
    # (every step stored): the same peak |midpoint deflection|, to the bit; and the sweep's
    # own peak differs from the thesis model's.
    from flexmech.studies.sweep import Sweep, run_summary

    axes = {"omega2": [40.0, 60.0], "n_masses": [7]}
    steps = 1440
    peaks = {}
    for model in ("foreshortening", "nonlinear"):
        fields = dict(LINKAGES[linkage])
        sweep = Sweep(
            "t",
            linkage=fields.pop("linkage"),
            axes=axes,
            mechanism=fields,
            cycles=1.0,
            steps_per_cycle=steps,
            model=model,
        )
        peaks[model] = run_summary(sweep, 0, 2)["peak_midpoint_deflection"].values
    for k, w in enumerate(axes["omega2"]):
        run = flexmech.simulate(
            **LINKAGES[linkage],
            omega2=w,
            n_masses=7,
            cycles=1.0,
            steps_per_cycle=steps,
            samples_per_cycle=steps,
            model="foreshortening",
        )
        assert peaks["foreshortening"][k] == np.abs(run["midpoint_deflection"].values).max()
    assert np.all(np.abs(peaks["foreshortening"] / peaks["nonlinear"] - 1) > 1e-4)


@pytest.mark.parametrize(
    "kind",
    [
        Mechanism,
        FourBar,
        pytest.param(functools.partial(FourBar, rocker_n_masses=4), id="four-bar, elastic rocker"),
    ],
)
def test_shooting_finds_the_foreshortening_models_steady_state(kind):
    # Newton on the one-revolution map of the foreshortening model: y(T) = y(0), and the
    # state is not the thesis model's (the models differ by ~1 % in deflection here).
    m = kind(n_masses=9).with_damping_ratio(0.02)
    settings_ = Settings(model="foreshortening")
    v0, vd0, residuals = shooting.shoot(m, settings_)
    assert residuals[-1] <= 1e-10
    run = drivers.run_case(m, Settings(cycles=1.0, model="foreshortening"), v0, vd0)
    scale = np.abs(run.V).max()
    assert np.abs(run.V[-1] - v0).max() <= 1e-9 * scale
    thesis_v0, _, _ = shooting.shoot(m)
    assert np.abs(thesis_v0 - v0).max() > 1e-4 * scale


@pytest.mark.parametrize("n", [1, 2, 9, 31])
@pytest.mark.parametrize("linkage", ["slider-crank", "four-bar open", "four-bar crossed"])
def test_a_block_gives_each_case_what_it_gets_alone(n, linkage):
    # Blocks of VECTOR_BLOCK cases or more march lane by lane (vectorised), smaller ones a
    # case at a time: both give every case the same bits, as the same arithmetic must; each
    # case of its own geometry, so of its own table.
    from flexmech.core.slider_crank.foreshortening import VECTOR_BLOCK

    rng = np.random.default_rng(n)
    B = VECTOR_BLOCK + 3

    def case():
        common = {
            "n_masses": n,
            "omega2": rng.uniform(20, 150),
            "mass_ratio": rng.uniform(0.1, 1.0),
        }
        if linkage == "slider-crank":
            return Mechanism(length_ratio=rng.uniform(0.2, 0.6), **common)
        return FourBar(
            length_ratio=rng.uniform(0.2, 0.35),
            ground_ratio=rng.uniform(1.0, 1.3),
            rocker_ratio=rng.uniform(0.9, 1.2),
            branch=linkage[9:],
            **common,
        )

    cases = [case() for _ in range(B)]
    states = [vibrating_state(m, rng, "both") for m in cases]
    code = linkage_of(cases[0]).code
    theta2 = 1.3
    tables = np.empty((B, 1, eom.table_width(code)))
    for k, m in enumerate(cases):
        eom.rigid_table(code, theta2, 0.0, linkage_of(m).geometry(m.as_dict()), tables[k])
    p = np.concatenate([drivers.case_constants(m) for m in cases])
    v = np.ascontiguousarray(np.array([s[0] for s in states]).T)
    vd = np.ascontiguousarray(np.array([s[1] for s in states]).T)
    vdd = np.zeros((n, B))
    work, acc, forces = eom.scratch(code, n, B)
    tab = np.arange(B, dtype=np.int64)
    eom.response(
        code, tables, tab, 0, v, vd, p, model_code("foreshortening"), vdd, work, acc, forces
    )
    for k, m in enumerate(cases):
        alone, alone_forces, _ = kernel(m, theta2, *states[k])
        assert np.array_equal(vdd[:, k], alone)
        assert np.array_equal(forces[k], alone_forces)
