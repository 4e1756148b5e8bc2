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
    """The validation report's Galerkin comparison at the case of its largest difference on
    the Chapter 3 grid (omega2 = 40 rad/s, M4/M3 = 0.1, L2/L3 = 0.5): max |Galerkin (6
    modes) - lumped Richardson limit of n = 31, 63| / peak, the 4.2e-4 of
    docs/validation.md (measured 4.178e-4).

    Margin 1 %: the number moves by 1.2e-8 of the peak when the lumped runs' RK4 step is
    halved and by 4e-12 when the Galerkin tolerance goes from 1e-7 to 1e-10, so 1 % (4e-6
    of the peak) is 300 times what the solvers' settings do to it, and any change of either
    model by more than that fails the test. (What it is made of: the Richardson limit's
    own remaining error, 4.0e-4, i.e. its change to the (63, 127) pair; against that
    pair's limit the difference is 8.9e-5, 5.7e-5 with 12 modes.)
    """
    mech = Mechanism(omega2=40.0, length_ratio=0.5, mass_ratio=0.1)
    theta = np.arange(0, 721, 1.0)
    g = galerkin.midpoint_history(
        mech, theta, validation.GALERKIN_MODES, rtol=validation.GALERKIN_RTOL
    )
    h = {
        n: midpoint(run_case(mech.replace(n_masses=n), Settings(model="linear")).V)
        for n in (15, 31, 63)
    }
    limit = validation.richardson(h[31], h[63], 62.5 / 30.5, 2.0)
    peak = np.abs(limit).max()
    assert np.abs(g - limit).max() / peak == pytest.approx(4.178e-4, rel=0.01)
    assert np.abs(g - h[15]).max() / peak > np.abs(g - limit).max() / peak  # it converges toward it


def test_richardson_and_order_on_a_known_sequence():
    # f(h) = 1 + h^2: from h = 0.2, 0.1, 0.05 the order is 2 and the limit 1 exactly.
    f = [1 + h**2 for h in (0.2, 0.1, 0.05)]
    assert validation.observed_order(*f, 2.0) == pytest.approx(2.0)
    assert validation.richardson(f[1], f[2], 2.0, 2.0) == pytest.approx(1.0)
