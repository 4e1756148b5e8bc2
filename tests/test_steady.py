"""Damping and the periodic steady state found by shooting."""

import math

import numpy as np
import pytest

from flexmech import Mechanism, ParameterError
from flexmech.model.lumped import lumped_frequencies
from flexmech.solve import floquet as stability
from flexmech.solve import shooting
from flexmech.solve.drivers import midpoint, run_case
from flexmech.solve.settings import Settings


def test_rayleigh_coefficients_give_the_asked_ratio_at_two_modes():
    # Chopra (2017), eq. 11.4.9: zeta_k = alpha/(2 w_k) + beta w_k/2, exact at w1 and w2 = 4 w1.
    m = Mechanism().with_damping_ratio(0.03)
    for w in (m.omega1, 4 * m.omega1):
        assert m.rayleigh_alpha / (2 * w) + m.rayleigh_beta * w / 2 == pytest.approx(0.03)
    with pytest.raises(ParameterError, match="rayleigh_alpha = -1.0 is not allowed"):
        Mechanism(rayleigh_alpha=-1.0)


def test_damped_multipliers_shrink_by_the_modal_damping():
    # A slow crank: the first mode decays by exp(-zeta_1 omega_1 T) over a revolution.
    m = Mechanism(n_masses=5, omega2=5.0).with_damping_ratio(0.02)
    w = lumped_frequencies(m)[0]
    zeta = m.rayleigh_alpha / (2 * w) + m.rayleigh_beta * w / 2
    mu = np.sort(np.abs(stability.multipliers(stability.monodromy(m))))[::-1]
    assert -math.log(mu[0]) / (w * m.cycle_time) == pytest.approx(zeta, rel=0.02)


def test_shooting_converges_quadratically_and_is_periodic():
    m = Mechanism(n_masses=9).with_damping_ratio(0.02)
    v0, vd0, residuals = shooting.shoot(m)
    assert residuals[-1] <= 1e-10 and len(residuals) <= 5
    # Newton on a nearly affine map: each residual at most the square of the one before
    # (times a modest constant), here 1 -> 2.5e-4 -> 5e-12.
    assert residuals[2] < 10 * residuals[1] ** 2
    run = run_case(m, Settings(cycles=1.0), v0, vd0)
    scale = np.abs(run.V).max()
    assert np.abs(run.V[-1] - v0).max() <= 1e-9 * scale  # it comes back: y(T) = y(0)


def test_shooting_agrees_with_integrating_until_the_transient_dies():
    m = Mechanism(n_masses=9).with_damping_ratio(0.02)
    v0, vd0, _ = shooting.shoot(m)
    shot = midpoint(run_case(m, Settings(cycles=1.0), v0, vd0).V)
    settled, revolutions = shooting.settled(m)
    # The transient decays by exp(-zeta omega1 T) = 0.45 a revolution: ~27 to reach 1e-9.
    assert 15 < revolutions < 60
    assert np.abs(shot - settled).max() <= 1e-8 * np.abs(settled).max()


def test_settling_gives_up_after_max_cycles_without_damping():
    with pytest.raises(ParameterError, match="no steady state"):
        shooting.settled(Mechanism(n_masses=5), max_cycles=5)
