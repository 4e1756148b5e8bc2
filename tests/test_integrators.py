"""Observed orders of the integrators on the full nonlinear model, and step refusal."""

import numpy as np
import pytest

import flexmech
from flexmech import ParameterError, Settings
from flexmech.solve.settings import resolve_steps, rk4_step_limit


def final_state(integrator, steps, n=5, **kw):
    ds = flexmech.simulate(
        n_masses=n,
        cycles=0.5,
        integrator=integrator,
        steps_per_cycle=steps,
        samples_per_cycle=4,
        **kw,
    )
    return ds["deflection"].values[-1]


def observed_orders(integrator, base, **kw):
    """p = log2(|y_h - y_h/2| / |y_h/2 - y_h/4|) on successive halvings of the step."""
    ys = [final_state(integrator, base * 2**k, **kw) for k in range(4)]
    d = np.array([np.max(np.abs(ys[k] - ys[k + 1])) for k in range(3)])
    return np.log2(d[:-1] / d[1:]), d


def test_rk4_is_fourth_order():
    orders, _ = observed_orders("rk4", 1440)
    assert orders[-1] == pytest.approx(4.0, abs=0.15)


@pytest.mark.parametrize("rho_inf", [0.5, 0.9, 1.0])
def test_generalized_alpha_is_second_order(rho_inf):
    orders, _ = observed_orders("generalized-alpha", 1440, rho_inf=rho_inf)
    assert orders[-1] == pytest.approx(2.0, abs=0.1)


def test_the_two_integrators_agree_at_fine_steps():
    fine_rk4 = final_state("rk4", 11520)
    _, d = observed_orders("generalized-alpha", 2880)
    ga = final_state("generalized-alpha", 23040)
    # The generalized-alpha error at its finest step, by Richardson: |y_h/2 - y_h/4| / (2^2 - 1).
    richardson = d[-1] / 3
    assert np.max(np.abs(ga - fine_rk4)) <= 2 * richardson
    assert np.max(np.abs(ga - fine_rk4)) <= 1e-4 * np.max(np.abs(fine_rk4))


def test_rk4_step_above_its_stability_limit_is_refused_with_the_limit():
    mech = flexmech.Mechanism(n_masses=9)
    limit = rk4_step_limit(mech)
    # 2 sqrt(2) / omega_max with omega_max = 10922 rad/s for n = 9 (modes.highest_frequency).
    assert limit == pytest.approx(2 * np.sqrt(2) / 10922.0, rel=1e-4)
    with pytest.raises(
        ParameterError, match=r"above its stability limit 0\.000259 s.*at least 720 steps"
    ):
        resolve_steps(mech, Settings(steps_per_cycle=360))
    assert resolve_steps(mech, Settings(steps_per_cycle=720)) == 720


def test_rk4_limit_grows_like_n_squared():
    limits = [rk4_step_limit(flexmech.Mechanism(n_masses=n)) for n in (16, 32, 64)]
    assert np.log2(limits[0] / limits[1]) == pytest.approx(2.0, abs=0.05)
    assert np.log2(limits[1] / limits[2]) == pytest.approx(2.0, abs=0.02)


def test_implicit_scheme_takes_steps_rk4_cannot():
    ds = flexmech.simulate(
        n_masses=31, cycles=0.5, integrator="generalized-alpha", steps_per_cycle=1440
    )
    assert np.all(np.isfinite(ds["deflection"].values))
    with pytest.raises(ParameterError, match="stability limit"):
        flexmech.simulate(n_masses=31, cycles=0.5, steps_per_cycle=1440)


def test_nonlinear_and_linear_models_agree_as_deflection_vanishes():
    # Deflection scales as 1/E; the nonlinear terms are products with v, so the relative
    # difference of the two models must fall in proportion (first order in v/L3).
    rel = []
    for E in (6.9e10, 6.9e11, 6.9e12):
        a = flexmech.simulate(E=E, cycles=1)["midpoint_deflection"].values
        b = flexmech.simulate(E=E, cycles=1, model="linear")["midpoint_deflection"].values
        rel.append(np.max(np.abs(a - b)) / np.max(np.abs(a)))
    slopes = np.log10(np.array(rel[:-1]) / np.array(rel[1:]))
    assert np.all(slopes == pytest.approx(1.0, abs=0.1))
    assert rel[-1] < 1e-3


@pytest.mark.parametrize("n", [1, 2, 3, 8, 40])
def test_band_cholesky_solves_the_iteration_matrix(n):
    from flexmech.core.banded import band_cholesky, band_solve
    from flexmech.model.lumped import stiffness_operator

    A = np.eye(n) + 1e-9 * stiffness_operator(n, 0.3048 / (2 * n))
    b = np.random.default_rng(n).normal(size=n)
    x = np.empty(n)
    band_solve(band_cholesky(A), b, x)
    assert np.allclose(x, np.linalg.solve(A, b), rtol=1e-12, atol=1e-14)
