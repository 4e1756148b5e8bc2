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


@pytest.mark.parametrize(
    "branch, measured, foreshortening", [("open", 0.0262, 0.00192), ("crossed", 0.0207, 0.00187)]
)
def test_the_four_bar_with_an_elastic_coupler_against_the_fe_beam(branch, measured, foreshortening):
    # The FE four-bar: the same ANCF coupler, pinned to the crank at A and at B to a rigid
    # rocker, a body turning about O4 (held) with the inertia I4 about O4; the start is the
    # rigid linkage's, from the dense reference's own solution. 16 elements are within
    # 1.6e-4 of the peak of 32 elements at twice the steps. The thesis model's limit
    # (Richardson on n = 31, 63) lies from it as it does on the slider-crank (RMS 2.94 %,
    # peaks within 0.2 %): RMS 2.62 % (open) and 2.07 % (crossed), peaks within 0.3 %, the
    # drift in phase that the chord's shortening gives. The foreshortening model's limit
    # closes it: RMS 0.192 % and 0.187 %, largest 0.44 %, peaks within 0.05 % (measured),
    # within the 0.2 % asked of the slider-crank's grid. Bounds: the thesis model's RMS
    # below the slider-crank grid's largest (3.61 %), peaks within 0.5 %; the measured RMS
    # of both to 0.3 % and 0.03 %. A rocker reaction of the wrong sign gives 4.96 % and
    # 1.1 % on the open branch (thesis model).
    mech = FourBar(branch=branch)
    _, v_fe = fe.fe_midpoint(mech, n_elements=16)
    ratio = (63 - 0.5) / (31 - 0.5)
    last = slice(360, None)
    for model, rms_measured, margin in (
        ("nonlinear", measured, 0.003),
        ("foreshortening", foreshortening, 0.0003),
    ):
        v31, v63 = (
            flexmech.simulate(linkage="four-bar", branch=branch, n_masses=n, model=model)[
                "midpoint_deflection"
            ].values
            for n in (31, 63)
        )
        limit = v63 + (v63 - v31) / (ratio**2 - 1)
        rms = np.sqrt(np.mean((limit[last] - v_fe[last]) ** 2)) / np.abs(v_fe[last]).max()
        assert rms == pytest.approx(rms_measured, abs=margin)
        assert abs(np.abs(limit).max() / np.abs(v_fe).max() - 1) < 0.005
    assert rms < 0.002  # the foreshortening model's, the last


def test_the_four_bar_with_both_links_elastic_against_the_fe_beams():
    # The FE four-bar with an elastic rocker (fe.fe_midpoints): the rocker as 16 ANCF cables
    # of its own section (here the coupler's) from O4, its first node held at O4 (a pin to
    # the ground), its last pinned to the coupler's at B, both links starting as the rigid
    # linkage moves at theta2 = 0; 16 + 16 elements at 8640 steps a revolution are within
    # 1.9e-4 (coupler) and 3.9e-4 (rocker) of the peaks of 32 + 32 at 34560 steps. As the
    # rocker's E grows (x10, x100, x1000; Newton's absolute tolerance raised as much) the FE
    # coupler's midpoint tends to the rigid rocker's of the same mass and inertia (1.5e-3,
    # 1.8e-4, 7e-5 of its peak) and the rocker's deflection falls as 1/E. Thesis model: both
    # links at n, Richardson on n = 31, 63 (the two lumped beams converge alike,
    # docs/model.md, 13; on n = 63, 127 the RMS below moves to 2.20 % and 2.99 %).
    mech = FourBar(rocker_n_masses=1)
    _, v_fe, w_fe = fe.fe_midpoints(mech, n_elements=16, rocker_elements=16)
    ratio = (63 - 0.5) / (31 - 0.5)
    last = slice(360, None)
    # Measured (second revolution; against the converged FE run in brackets): the
    # coupler's midpoint RMS 2.226 % (2.228 %), largest 3.67 % of the peak, peak 0.94 %
    # low; the rocker's midpoint RMS 2.982 % (2.982 %), largest 7.75 %, peak 0.51 % low.
    # The coupler's gap is the rigid rocker's: 2.62 % with the default rigid rocker
    # (M4 = 0.25 M3), 2.24 % with a rigid rocker of this one's mass and inertia (0.9 M3,
    # I4 = M4 L4^2/3): the drift in phase of its free vibration that the chord's
    # shortening (left out of the thesis model) gives. The rocker's chord shortens too
    # (~6e-5 m at its peak, for a half sine) and drifts in the same way (with a coupler
    # 100 times stiffer: RMS 2.77 %, first revolution 1.38 %, peaks within 0.2 %); the
    # coupler's shortening, which moves B and so turns the rocker, is the likely rest
    # (first revolution 4.26 % here). Below that, the links' axial stretch, also absent
    # from the thesis model, puts the FE rocker's frequency 9e-5 below the lumped one's
    # (EA x 100 halves that; at omega2 = 10 rad/s, deflections 27 times smaller, it is
    # the whole gap, 2.2 % largest over 78 periods), an estimated < 0.4 % here over 15.6
    # periods. Margins: 0.1 % on the RMS, 0.2 % on the largest and on the peaks.
    # The foreshortening model with both chords shortening (docs/model.md, Section 15)
    # closes both gaps: measured, the coupler's RMS 0.145 % (largest 0.27 %, peak 0.02 %
    # low), the rocker's 0.135 % (0.30 %, 0.02 % low), first revolution 0.04 % and 0.05 %;
    # within the 0.2 % asked of the slider-crank's grid. Margins 0.03 % on its RMS (as the
    # rigid rocker's above) and 0.1 % on the rest.
    measured = {
        "nonlinear": (0.001, 0.002, [(0.0223, 0.0367, -0.0094), (0.0298, 0.0775, -0.0051)]),
        "foreshortening": (
            0.0003,
            0.001,
            [(0.00145, 0.00274, -0.00017), (0.00135, 0.00302, -0.00024)],
        ),
    }
    for model, (rms_margin, margin, rows) in measured.items():
        runs = [
            flexmech.simulate(linkage="four-bar", rocker_n_masses=n, n_masses=n, model=model)
            for n in (31, 63)
        ]
        names = ("midpoint_deflection", "rocker_midpoint_deflection")
        for name, fe_history, (rms_measured, largest, peak) in zip(
            names, (v_fe, w_fe), rows, strict=True
        ):
            v31, v63 = (ds[name].values for ds in runs)
            limit = v63 + (v63 - v31) / (ratio**2 - 1)
            d = limit - fe_history
            rms = np.sqrt(np.mean(d[last] ** 2)) / np.abs(fe_history[last]).max()
            assert rms == pytest.approx(rms_measured, abs=rms_margin)
            relative = np.abs(d).max() / np.abs(fe_history).max()
            assert relative == pytest.approx(largest, abs=margin)
            high = np.abs(limit).max() / np.abs(fe_history).max() - 1
            assert high == pytest.approx(peak, abs=margin)
    assert rms < 0.002  # the foreshortening model's, the last
