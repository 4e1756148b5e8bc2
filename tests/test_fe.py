"""The finite-element reference (Exudyn ANCF cables) against analysis, and the thesis model's
measured gap to it (``flexmech.verification.fe``)."""

import numpy as np
import pytest

import flexmech
from flexmech.model import FourBar
from flexmech.model.mechanism import Mechanism
from flexmech.verification import fe

pytestmark = pytest.mark.slow


def quasi_static_midpoint(mech, theta2):
    """Midpoint deflection of the pinned beam under the rigid-body inertia load [m].

    The load along j, q = -rho A (aA_y + alpha3 x), is linear in x, so its midpoint
    deflection is that of the uniform load q(L3/2): 5 q(L3/2) L3^4/(384 EI).
    """
    L2, L, w = mech.L2, mech.L3, mech.omega2
    th3 = np.arcsin(-L2 * np.sin(theta2) / L)
    om3 = -L2 * w * np.cos(theta2) / (L * np.cos(th3))
    al3 = (L2 * w**2 * np.sin(theta2) + L * om3**2 * np.sin(th3)) / (L * np.cos(th3))
    aAy = L2 * w**2 * (np.cos(theta2) * np.sin(th3) - np.sin(theta2) * np.cos(th3))
    return -5.0 * mech.rho * mech.A * L**4 * (aAy + al3 * L / 2) / (384.0 * mech.EI)


def test_slow_crank_gives_the_quasi_static_beam_plus_the_start_up_vibration():
    mech = Mechanism(omega2=1.0)
    # 8 elements: 5e-4 of the peak from 64 at omega2 = 50; 14400 steps resolve omega1 by 46.
    theta, v = fe.fe_midpoint(mech, cycles=1, n_elements=8, steps_per_cycle=14400)
    q = quasi_static_midpoint(mech, theta)
    err = np.abs(v - q).max() / np.abs(q).max()
    # From v = dv/dt = 0 under a load growing at dq/dtheta(0) the beam keeps a free vibration
    # of relative size c omega2/omega1, c = |dq/dtheta(0)|/max|q| (1.9; tests/test_limits.py);
    # measured: 0.00607 against c omega2/omega1 = 0.00603. Both the sign convention and the
    # amplitude are checked: a wrong sign gives err ~ 2, a wrong EI/(rho A) a wrong q.
    fine = np.linspace(0.0, 2.0 * np.pi, 7201)
    qf = quasi_static_midpoint(mech, fine)
    expected = abs(np.gradient(qf, fine)[0]) / np.abs(qf).max() * mech.omega2 / mech.omega1
    assert err == pytest.approx(expected, rel=0.05)


def test_thesis_model_limit_is_three_percent_from_the_fe_beam_on_the_example():
    # FE: 16 elements, 8640 generalized-alpha steps a revolution (rho_inf 0.95): 1.5e-5 of the
    # peak from the converged run (32 elements, 34560 steps: 2e-6 from 64 elements, 3e-6
    # from its Richardson limit in the step). Thesis model: Richardson limit of n = 31, 63.
    _, v_fe = fe.fe_midpoint(Mechanism(), n_elements=16, steps_per_cycle=8640)
    v31, v63 = (flexmech.simulate(n_masses=n)["midpoint_deflection"].values for n in (31, 63))
    ratio = (63 - 0.5) / (31 - 0.5)  # mass spacing L3/n, as studies/validation.py
    limit = v63 + (v63 - v31) / (ratio**2 - 1)
    last = slice(360, None)  # the second revolution
    d = limit - v_fe
    rms = np.sqrt(np.mean(d[last] ** 2)) / np.abs(v_fe[last]).max()
    # Measured against the converged FE run: RMS 2.937 % (0.90 % over the first revolution),
    # largest difference 4.42 % of the peak, peaks within 0.2 %. The gap is the free vibration
    # at omega1 drifting in phase: the FE beam's is 0.19 % faster. The thesis model leaves out
    # the chord's shortening (here up to 1.1e-4 m), which accelerates the slider by an
    # extra 7.5 % of its rigid inertia force.
    assert rms == pytest.approx(0.0294, abs=0.001)
    assert np.abs(d).max() / np.abs(v_fe).max() == pytest.approx(0.0442, abs=0.002)
    assert abs(np.abs(limit).max() / np.abs(v_fe).max() - 1) < 0.005


@pytest.mark.parametrize("branch, measured", [("open", 0.0262), ("crossed", 0.0207)])
def test_the_four_bar_with_an_elastic_coupler_against_the_fe_beam(branch, measured):
    # The FE four-bar: the same ANCF coupler, pinned to the crank at A and at B to a rigid
    # rocker, a body turning about O4 (held) with the inertia I4 about O4; the start is the
    # rigid linkage's, from the dense reference's own solution. 16 elements are within
    # 1.6e-4 of the peak of 32 elements at twice the steps. The thesis model's limit
    # (Richardson on n = 31, 63) lies from it as it does on the slider-crank (RMS 2.94 %,
    # peaks within 0.2 %): RMS 2.62 % (open) and 2.07 % (crossed), peaks within 0.3 %, the
    # same drift in phase that the chord's shortening gives the slider-crank (the four-bar has
    # no foreshortening kernel yet to close it). Bounds: RMS below the slider-crank grid's
    # largest (3.61 %) and peaks within 0.5 %. A rocker reaction of the wrong sign gives
    # 4.96 % and 1.1 % on the open branch.
    mech = FourBar(branch=branch)
    _, v_fe = fe.fe_midpoint(mech, n_elements=16)
    v31, v63 = (
        flexmech.simulate(linkage="four-bar", branch=branch, n_masses=n)[
            "midpoint_deflection"
        ].values
        for n in (31, 63)
    )
    ratio = (63 - 0.5) / (31 - 0.5)
    limit = v63 + (v63 - v31) / (ratio**2 - 1)
    last = slice(360, None)
    rms = np.sqrt(np.mean((limit[last] - v_fe[last]) ** 2)) / np.abs(v_fe[last]).max()
    assert rms < 0.0361
    assert rms == pytest.approx(measured, abs=0.003)
    assert abs(np.abs(limit).max() / np.abs(v_fe).max() - 1) < 0.005
