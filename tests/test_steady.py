"""Damping and the periodic steady state found by shooting."""

import math

import numpy as np
import pytest

from flexmech import Mechanism, ParameterError
from flexmech.core import eom, layout
from flexmech.core.rk4 import rk4
from flexmech.model.lumped import lumped_frequencies
from flexmech.solve import floquet as stability
from flexmech.solve import shooting
from flexmech.solve.drivers import case_constants, midpoint, run_case
from flexmech.solve.linkages import SLIDER_CRANK
from flexmech.solve.settings import Settings
from flexmech.verification import reference


def test_rayleigh_coefficients_give_the_asked_ratio_at_two_modes():
    # Chopra (2017), eq. 11.4.9: zeta_k = alpha/(2 w_k) + beta w_k/2, exact at w1 and w2 = 4 w1.
    m = Mechanism().with_damping_ratio(0.03)
    for w in (m.omega1, 4 * m.omega1):
        assert m.rayleigh_alpha / (2 * w) + m.rayleigh_beta * w / 2 == pytest.approx(0.03)
    with pytest.raises(ParameterError, match="rayleigh_alpha = -1.0 is not allowed"):
        Mechanism(rayleigh_alpha=-1.0)


def free_decay(mech, v0, steps, n_steps):
    """RK4 (the package's kernel) from the deflections v0 (n, B) at rest, dv = 0.

    The crank-angle terms are those of a crank of zero length: L2/L3 = 0 makes every one
    that the thesis kernel reads vanish (crank-pin acceleration, omega3, alpha3, the
    slider force and tan theta3 are all proportional to L2; the table's eighth column,
    cos theta3, is 1), so the coupler is the beam at rest,
    ddv = -S v - (alpha + beta S) dv, for any omega2. The step is 2 pi/(omega2 steps).
    """
    n, B = v0.shape
    table = np.empty((1, 2 * steps, eom.table_width(SLIDER_CRANK.code)))
    eom.rigid_table(SLIDER_CRANK.code, 0.0, math.pi / steps, np.zeros(2), table[0])
    assert not table[..., :7].any() and np.all(table[..., 7] == 1.0)
    p = np.repeat(case_constants(mech), B, axis=0)
    V, VD = np.zeros((2, n_steps + 1, n, B))
    status, stop = np.zeros((2, B), np.int64)
    summary = np.zeros((B, layout.N_SUMMARY))
    rk4(
        SLIDER_CRANK.code,
        p,
        table,
        np.zeros(B, np.int64),
        layout.MODEL_NONLINEAR,
        np.ascontiguousarray(v0),
        np.zeros((n, B)),
        steps,
        n_steps,
        1,
        V,
        VD,
        status,
        stop,
        summary,
    )
    assert np.all(status == layout.OK)
    return V


def decay_fit(q, dt):
    """Damping ratio and undamped frequency [rad/s] of one damped mode sampled every dt.

    Samples of q = Re(c z^j), z = exp(lambda dt), satisfy q_{j+1} = 2 Re(z) q_j - |z|^2
    q_{j-1} (Prony's linear prediction); least squares gives p1 = 2 Re z, p2 = |z|^2,
    then Re lambda = ln(p2)/(2 dt), Im lambda = arccos(p1/(2 sqrt p2))/dt, and
    zeta = -Re lambda/|lambda|, omega = |lambda|.
    """
    p1, p2 = np.linalg.lstsq(np.stack([q[1:-1], -q[:-2]], axis=1), q[2:], rcond=None)[0]
    sigma = math.log(p2) / (2 * dt)
    omega_d = math.acos(p1 / (2 * math.sqrt(p2))) / dt
    return -sigma / math.hypot(sigma, omega_d), math.hypot(sigma, omega_d)


DAMPINGS = {
    "both modes 1, 2 at 0.02": lambda m: m.with_damping_ratio(0.02),
    "mass-proportional": lambda m: m.replace(rayleigh_alpha=2 * 0.02 * m.omega1),
    "stiffness-proportional": lambda m: m.replace(rayleigh_beta=2 * 0.02 / m.omega1),
}


@pytest.mark.parametrize(
    "n, damping",
    [(9, name) for name in DAMPINGS]
    + [(2, "both modes 1, 2 at 0.02"), (1, "both modes 1, 2 at 0.02")],
)
def test_free_decay_of_each_mode_has_the_requested_damping_ratio(n, damping):
    """Mode k of the lumped coupler at rest, started alone from its shape, decays with
    zeta_k = alpha/(2 omega_k) + beta omega_k/2 (docs/model.md, section 7), measured from
    its modal coordinate's free decay under the package's RK4.

    The modes (omega_k, shapes) are the eigenpairs of the reference's dense S =
    -EI (m G)^-1 K (flexmech.verification.reference), not of the kernel's operators. With
    Rayleigh damping the modes stay uncoupled, so the start phi_k excites mode k alone
    and its coordinate q = phi_k . v is exactly q'' + 2 zeta_k omega_k q' + omega_k^2 q = 0,
    eigenvalue lambda = -zeta_k omega_k + i omega_k sqrt(1 - zeta_k^2).

    Tolerance, from the integrator's error: RK4 multiplies the mode by R(lambda h) =
    exp(lambda h) - (lambda h)^5/120 - ... a step, so the measured eigenvalue is
    ln R(lambda h)/h = lambda (1 + eps), eps = -(lambda h)^4/120 (1 - 5 lambda h/6 + ...),
    |eps| <= (omega_k h)^4 (1 + omega_k h)/120. zeta = -cos(arg lambda) moves by at most
    |Im eps| <= |eps| and omega = |lambda| by at most |eps| relative. The step is
    0.1/omega_K (K the highest mode measured), so |eps| <= 9e-7 at mode K and 2e-10 at
    mode 1 of n = 9. (Observed: the measured zeta equals that of ln R(lambda h) to 2e-15.)
    """
    mech = DAMPINGS[damping](Mechanism(n_masses=n))
    S = reference.stiffness_per_mass(mech)
    omega_sq, shapes = np.linalg.eigh(0.5 * (S + S.T))
    omega = np.sqrt(omega_sq)
    modes = min(3, n)
    steps = math.ceil(mech.cycle_time * omega[modes - 1] / 0.1)
    h = mech.cycle_time / steps
    V = free_decay(mech, 1e-3 * mech.L3 * shapes[:, :modes], steps, 2 * steps)
    for k in range(modes):
        zeta = mech.rayleigh_alpha / (2 * omega[k]) + mech.rayleigh_beta * omega[k] / 2
        q = V[:, :, k] @ shapes[:, k]
        # About 10 samples a period: Prony's two columns are well apart.
        stride = max(1, round(0.6 / (omega[k] * h)))
        zeta_measured, omega_measured = decay_fit(q[::stride], stride * h)
        eps = (omega[k] * h) ** 4 * (1 + omega[k] * h) / 120
        assert abs(zeta_measured - zeta) <= eps, (k + 1, zeta_measured, zeta)
        assert abs(omega_measured / omega[k] - 1) <= eps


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
