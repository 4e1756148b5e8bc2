"""Reliability, second round: no false verdicts, bounded resources, warnings everywhere.

A failed computation is a failure (status, message, exit 1), never a verdict; what cannot
fit in memory or time is refused in one line before it allocates; every entry point
applies the validity checks, and a sweep counts them.
"""

import math

import numpy as np
import pytest

import flexmech
from flexmech import FlexmechWarning, Mechanism, ParameterError, Settings, SolverError
from flexmech.cli import main
from flexmech.io.storage import read_dataset
from flexmech.model.lumped import lumped_frequencies, stiffness_operator
from flexmech.solve import budget, drivers, floquet
from flexmech.solve import settings as solve_settings
from flexmech.solve.settings import generalized_alpha_coefficients, rk4_step_limit
from flexmech.studies import stability, sweep


def one_line(text):
    lines = [line for line in text.splitlines() if line.strip()]
    assert len(lines) == 1, text
    return lines[0]


# Finding 3: false stability verdicts -----------------------------------------------------


def test_a_failed_monodromy_is_a_failure_with_exit_1_not_a_verdict(tmp_path, capsys, monkeypatch):
    # Newton allowed no iteration: every column fails. That is a failed computation.
    monkeypatch.setattr(floquet, "MAX_NEWTON_ITERATIONS", 0)
    with pytest.raises(SolverError, match="Newton iterations did not converge"):
        floquet.monodromy(Mechanism(n_masses=3), 72)
    out = tmp_path / "f.nc"
    assert main(["stability", "--n-masses", "3", "--steps-per-cycle", "72", "-o", str(out)]) == 1
    captured = capsys.readouterr()
    assert one_line(captured.err).startswith("flexmech: failed: ")
    assert "UNSTABLE" not in captured.out and not out.exists()


def test_multipliers_of_a_matrix_that_is_not_finite_are_refused():
    with pytest.raises(SolverError, match="not finite"):
        floquet.multipliers(np.full((2, 2), np.inf))


@pytest.mark.parametrize("damping", [dict(rayleigh_beta=1e-3), dict(rayleigh_alpha=1e4)])
def test_damped_monodromy_converges_and_is_stable(damping, tmp_path, capsys):
    # Newton's matrix without the damping term diverged (|gamma' beta S| ~ 2 here).
    mech = Mechanism(n_masses=5, **damping)
    mu = floquet.multipliers(floquet.monodromy(mech))
    assert np.all(np.isfinite(mu)) and np.abs(mu[0]) < 1.0
    flags = [f"--{k.replace('_', '-')}" for k in damping] + [str(v) for v in damping.values()]
    out = tmp_path / "d.nc"
    assert main(["stability", "--n-masses", "5", flags[0], flags[1], "-o", str(out)]) == 0
    assert "(stable)" in capsys.readouterr().out


def test_the_iteration_matrix_is_unchanged_without_damping_and_is_the_jacobian_with_it():
    from flexmech.core.banded import band_cholesky

    mech = Mechanism(n_masses=7)
    coeffs = generalized_alpha_coefficients(0.9)
    am, af, gamma, beta = coeffs
    dt = mech.cycle_time / 4096
    n = mech.n_masses
    S = mech.EI / (mech.M3 / n) * stiffness_operator(n, mech.L3 / (2 * n))
    bp = dt * dt * beta * (1 - af) / (1 - am)
    gp = dt * gamma * (1 - af) / (1 - am)
    before = band_cholesky(np.eye(n) + bp * S)
    assert drivers.iteration_matrix(mech, dt, coeffs).tobytes() == before.tobytes()
    # With damping: the Jacobian of x - f(vhat + beta' x, vdhat + gamma' x), by differences
    # of the linear model at a crawling crank (its crank-angle terms vanish).
    damped = Mechanism(n_masses=7, omega2=1e-3, rayleigh_alpha=300.0, rayleigh_beta=2e-4)
    zero = np.zeros(n)
    f0 = drivers.response(damped, 0.3, zero, zero, model="linear")[0]
    J = np.eye(n)
    for k in range(n):
        e = np.zeros(n)
        e[k] = 1e-6
        f = drivers.response(damped, 0.3, bp * e, gp * e, model="linear")[0]
        J[:, k] -= (f - f0) / 1e-6
    L = drivers.iteration_matrix(damped, dt, coeffs)
    lower = np.diag(L[:, 0]) + np.diag(L[1:, 1], -1) + np.diag(L[2:, 2], -2)
    assert np.allclose(lower @ lower.T, J, rtol=1e-6, atol=1e-9)


def test_rk4_exit_radius_leaves_the_region_once_on_every_ray():
    x = np.linspace(-1.0, -1e-6, 401)
    r = solve_settings.rk4_exit_radius(x)
    for xi, ri in zip(x[::40], r[::40]):
        z = np.linspace(1e-3, 4.0, 4000) * (xi + 1j * math.sqrt(1 - xi * xi))
        stable = np.abs(1 + z + z**2 / 2 + z**3 / 6 + z**4 / 24) <= 1
        assert np.all(np.diff(stable.astype(int)) <= 0)  # one exit
        assert abs(np.abs(z[stable][-1]) - ri) < 2e-3
    assert r.max() <= solve_settings.RK4_LARGEST_RADIUS
    assert r[0] == pytest.approx(2.785293563, abs=1e-8)  # the real axis


def test_rk4_limit_takes_the_damped_spectrum():
    mech = Mechanism()
    # Undamped: today's value, bit for bit.
    w = lumped_frequencies(mech)
    undamped = rk4_step_limit(mech)
    assert undamped == 2.0 * math.sqrt(2.0) / float(w[-1])
    for damping in (dict(rayleigh_beta=1e-3), dict(rayleigh_alpha=1e4), dict(rayleigh_beta=1e-6)):
        a, b = damping.get("rayleigh_alpha", 0.0), damping.get("rayleigh_beta", 0.0)
        h = solve_settings.damped_rk4_limit(w, a, b)
        lam = np.concatenate([np.roots([1.0, a + b * wk**2, wk**2]) for wk in w])

        def growth(step):
            z = lam * step
            return np.abs(1 + z + z**2 / 2 + z**3 / 6 + z**4 / 24).max()

        assert growth(h * (1 - 1e-9)) <= 1 + 1e-12
        assert growth(h * (1 + 1e-6)) > 1
        # The step limit: the damped one, never above the undamped one.
        assert rk4_step_limit(mech.replace(**damping)) == min(h, undamped)
    assert solve_settings.damped_rk4_limit(w, 0.0, 1e-3) < undamped / 10
    # The reported case: the stiffness-proportional damping's limit is 11 times smaller.
    ds = flexmech.simulate(rayleigh_beta=1e-3, cycles=0.25)
    assert np.all(np.isfinite(ds["deflection"].values))
    # A lower bound of the highest frequency, without the spectrum, for the early refusals.
    for n in (1, 2, 9, 40):
        m = Mechanism(n_masses=n)
        ratio = solve_settings.highest_frequency_bound(m) / lumped_frequencies(m)[-1]
        assert 0.9 < ratio <= 1 + 1e-12


def test_stability_messages_name_no_choice_the_user_did_not_make(tmp_path, capsys):
    # No --steps-per-cycle: a valid step is chosen (a coupler with no bending stiffness
    # needs more steps than the bending modes' rule gives), and the verdict is computed.
    mech = Mechanism(E=1e-3)
    assert floquet.largest_modulus(mech) > 1e10
    # A step count the user did give is refused naming it, not an integrator.
    out = tmp_path / "s.nc"
    assert main(["stability", "--steps-per-cycle", "4", "-o", str(out)]) == 2
    line = one_line(capsys.readouterr().err)
    assert "steps_per_cycle = 4" in line and "generalized-alpha" not in line
    with pytest.raises(ParameterError, match="steps_per_cycle = 100") as info:
        floquet.monodromy(Mechanism(), 100, method="rk4")
    assert "integrator" not in str(info.value)


# Finding 4: unbounded resources ----------------------------------------------------------


@pytest.mark.parametrize(
    "kwargs, estimate",
    [
        (dict(n_masses=100000), "mass-steps"),  # before its 80 GB eigenproblem
        (dict(n_masses=100000, integrator="generalized-alpha"), "memory"),
        (dict(cycles=1e6), "memory"),
        (dict(samples_per_cycle=10**10), "memory"),
        (dict(steps_per_cycle=10**12), "mass-steps"),
        (dict(dt=1e-15), "mass-steps"),
        (dict(omega2=1e-9), "mass-steps"),
        (dict(E=1e30), "mass-steps"),
        (dict(n_masses=20000), "mass-steps"),
    ],
)
def test_what_cannot_fit_is_refused_before_it_allocates(kwargs, estimate):
    with pytest.raises(ParameterError, match=f"needs an estimated .*{estimate}.* above the limit"):
        flexmech.simulate(**kwargs)


def test_refusals_on_the_command_line_are_one_line(tmp_path, capsys):
    for args in (
        ["simulate", "--n-masses", "100000"],
        ["simulate", "--cycles", "1e6"],
        ["stability", "--omega2", "1e-9"],
        ["stability", "--n-masses", "100000"],
        ["sweep", "--omega2", "1:2:10000", "--E", "1e10:1e11:10000", "--rho", "1e3:2e3:10000"],
    ):
        assert main([*args, "-o", str(tmp_path / "x.nc")]) == 2, args
        line = one_line(capsys.readouterr().err)
        assert line.startswith("flexmech: error: ") and "above the limit" in line, line


def test_the_limits_come_from_this_machine():
    import os

    total = os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    assert budget.memory_limit() == budget.MEMORY_FRACTION * total
    assert budget.format_bytes(12.8 * 2**50) == "12.8 PiB"


def test_a_long_rk4_run_shows_progress_and_is_bit_identical_in_segments(monkeypatch, capsys):
    mech = Mechanism(n_masses=5)
    settings = Settings(cycles=1.5, samples_per_cycle=90)
    whole = drivers.run_case(mech, settings)
    assert capsys.readouterr().err == ""
    # Segments of 7 samples: most start inside a revolution, at an offset of the table.
    monkeypatch.setattr(budget, "PROGRESS_WORK", 0)
    monkeypatch.setattr(budget, "SEGMENT_WORK", 5 * 7 * whole.steps_per_cycle / 90)
    parts = drivers.run_case(mech, settings)
    assert parts.V.tobytes() == whole.V.tobytes() and parts.VD.tobytes() == whole.VD.tobytes()
    err = capsys.readouterr().err
    assert "flexmech: RK4, 5 masses" in err and "100% done" in err
    # A failure is found at the same step in segments as in one call.
    failing = Mechanism(n_masses=5, omega2=900.0)
    with pytest.raises(SolverError) as segmented:
        drivers.run_case(failing, settings)
    monkeypatch.setattr(budget, "PROGRESS_WORK", math.inf)
    with pytest.raises(SolverError) as single:
        drivers.run_case(failing, settings)
    assert str(segmented.value) == str(single.value)


def test_long_runs_that_cannot_be_cut_say_so_and_the_monodromy_shows_progress(monkeypatch, capsys):
    monkeypatch.setattr(budget, "PROGRESS_WORK", 0)
    mech = Mechanism(n_masses=3)
    assert floquet.monodromy(mech, 72).shape == (6, 6)
    assert "flexmech: monodromy, 7 runs of 3 masses" in capsys.readouterr().err
    drivers.run_case(mech, Settings(cycles=0.1, integrator="generalized-alpha"))
    assert "no progress is shown until it ends" in capsys.readouterr().err


def test_a_shooting_that_fails_is_a_failure_not_bad_input():
    from flexmech.solve import shooting

    with pytest.raises(SolverError, match="shooting did not converge"):
        shooting.shoot(Mechanism(n_masses=3), max_iter=1)


def test_a_sweep_too_large_for_memory_is_refused_before_it_checks_its_cases():
    axes = {k: {"linspace": [1.0, 2.0, 10**4]} for k in ("omega2", "rho")}
    axes["E"] = {"linspace": [1e10, 1e11, 10**4]}
    with pytest.raises(ParameterError, match=r"of 1000000000000 cases .* above the limit"):
        sweep.Sweep("huge", axes=axes)


# Finding 8: warnings missing -------------------------------------------------------------


def test_a_sweep_summary_counts_its_warnings():
    sw = sweep.Sweep(
        "w", axes={"omega2": [50.0, 200.0], "h": [0.00206, 0.05], "n_masses": [3]}, cycles=0.5
    )
    ds = sweep.run_summary(sw, 0, sw.n_cases)
    ds.attrs.update(sweep.sweep_attributes(sw))
    found = sweep.summary_warnings(ds)
    assert any(
        w.startswith("1 of 4 cases: peak midpoint deflection breaks the small-deflection")
        for w in found
    )
    assert any(
        w.startswith("2 of 4 cases: coupler too thick for Euler-Bernoulli theory") for w in found
    )
    assert any(
        w.startswith("1 of 4 cases: crank speed near or above the first natural frequency")
        for w in found
    )
    with pytest.warns(FlexmechWarning, match="of 4 cases"):
        sweep.record_warnings(ds)
    assert ds.attrs["warnings"] == "; ".join(found)
    quiet = sweep.run_summary(sweep.Sweep("q", axes={"omega2": [50.0], "n_masses": [3]}), 0, 1)
    assert sweep.summary_warnings(quiet) == []


def test_stability_records_and_prints_the_input_warnings(tmp_path, capsys):
    ds = stability.stability_dataset(Mechanism(h=0.05, n_masses=3))
    assert "coupler too thick for Euler-Bernoulli theory" in ds.attrs["warnings"]
    out = tmp_path / "s.nc"
    assert main(["stability", "--h", "0.05", "--n-masses", "3", "-o", str(out)]) == 0
    err = capsys.readouterr().err
    assert "flexmech: warning: coupler too thick for Euler-Bernoulli theory" in err
    assert "coupler too thick" in read_dataset(out).attrs["warnings"]
    assert "warnings" not in stability.stability_dataset(Mechanism(n_masses=3)).attrs


def test_the_rk4_step_warning_does_not_blame_generalized_alpha():
    from flexmech.model.validity import step_warnings

    mech = Mechanism(n_masses=1)
    dt = 1.5 / mech.omega1
    assert "generalized-alpha" in step_warnings(mech, dt)[0]
    assert "generalized-alpha" not in step_warnings(mech, dt, "rk4")[0]


def test_a_run_shorter_than_one_sample_is_refused():
    # cycles = 1e-300 passed the whole-number test (1e-298 samples rounds to 0) and wrote a
    # dataset of no revolution at all.
    with pytest.raises(ParameterError, match="at least one sample"):
        Settings(cycles=1e-300)
    assert Settings(cycles=1 / 360).cycles == pytest.approx(1 / 360)
