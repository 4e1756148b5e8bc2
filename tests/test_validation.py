"""The second discretisation and the report's helpers."""

import numpy as np
import pytest

from flexmech import Mechanism
from flexmech.model.lumped import pinned_beam_frequencies
from flexmech.solve.drivers import midpoint, run_case
from flexmech.solve.settings import Settings
from flexmech.studies import validation
from flexmech.verification import galerkin


def test_galerkin_at_rest_has_the_pinned_beam_frequencies():
    # With omega2 -> 0 the Galerkin stiffness is EI (k pi/L)^4 per modal mass rho A L/2:
    # exactly the analytic omega_k^2 of the pinned-pinned beam (the sine modes are its modes).
    mech = Mechanism(omega2=1e-6)
    model = galerkin.GalerkinModel(mech, modes=3)
    omega = np.sqrt(model.stiff / (mech.rho * mech.A))
    assert np.allclose(omega, pinned_beam_frequencies(mech, 3), rtol=1e-12)


def test_galerkin_agrees_with_the_lumped_limit():
    mech = Mechanism(omega2=60.0, length_ratio=0.4, mass_ratio=0.5)
    theta = np.arange(0, 721, 1.0)
    g = galerkin.midpoint_history(
        mech, theta, validation.GALERKIN_MODES, rtol=validation.GALERKIN_RTOL
    )
    h = {
        n: midpoint(run_case(mech.replace(n_masses=n), Settings(model="linear")).V)
        for n in (15, 31, 63)
    }
    r1 = validation.richardson(h[15], h[31], 30.5 / 14.5, 2.0)
    r2 = validation.richardson(h[31], h[63], 62.5 / 30.5, 2.0)
    peak = np.abs(r2).max()
    # Expected difference: the Richardson limit's own uncertainty (its change from the
    # (15, 31) to the (31, 63) pair) plus the 6-mode truncation (4e-5 of the peak against
    # 12 modes on the example, measured in galerkin's module text).
    bound = np.abs(r2 - r1).max() / peak + 1e-4
    assert np.abs(g - r2).max() / peak <= bound
    assert np.abs(g - h[15]).max() / peak > np.abs(g - r2).max() / peak  # it converges toward it


def test_richardson_and_order_on_a_known_sequence():
    # f(h) = 1 + h^2: from h = 0.2, 0.1, 0.05 the order is 2 and the limit 1 exactly.
    f = [1 + h**2 for h in (0.2, 0.1, 0.05)]
    assert validation.observed_order(*f, 2.0) == pytest.approx(2.0)
    assert validation.richardson(f[1], f[2], 2.0, 2.0) == pytest.approx(1.0)
