"""Analytic limits of the flexible model: stiff, quasi-static, slow-speed scaling."""

import math

import numpy as np
import pytest

import flexmech
from flexmech.core.slider_crank.kinematics import rigid_joint_forces
from flexmech.io.case import JOINT_FORCES
from flexmech.model.lumped import lumped_frequencies


def test_stiff_limit_gives_no_deflection_and_the_rigid_joint_forces():
    flexible = flexmech.simulate(cycles=1)
    with pytest.warns(flexmech.FlexmechWarning, match="does not resolve the first mode"):
        stiff = flexmech.simulate(
            E=6.9e10 * 1e6, cycles=1, integrator="generalized-alpha", rho_inf=0.5
        )
    ratio = float(np.abs(stiff["deflection"]).max() / np.abs(flexible["deflection"]).max())
    # Quasi-static deflection is proportional to 1/E, so the ratio is 1e-6 divided by the
    # flexible case's dynamic amplification, which lies between 1 and 2 (2 is the dynamic
    # load factor of a load applied suddenly from rest; the example's is gentler).
    assert 5e-7 < ratio < 1e-6
    mech = flexmech.Mechanism()
    n = mech.n_masses
    IG = mech.M3 * mech.L3**2 * (1 - 1 / n**2) / 12  # the lumped bar's centroidal inertia
    theta = np.radians(stiff["crank_angle"].values)
    rigid = np.array(
        [rigid_joint_forces(t, mech.L2, mech.L3, mech.omega2, mech.M3, mech.M4, IG) for t in theta]
    )
    got = np.stack([stiff[k].values for k in JOINT_FORCES], axis=1)
    scale = np.abs(rigid).max()
    # Deviation of order (v/L3) ~ 1e-8 plus the decaying start-up transient of the stiff modes.
    assert np.abs(got - rigid).max() / scale < 1e-6
    flex = np.stack([flexible[k].values for k in JOINT_FORCES], axis=1)
    assert np.abs(flex - rigid).max() / scale > 1e-2  # the flexible coupler does differ


def quasi_static_midpoint(mech, theta2):
    """Midpoint deflection of the continuous pinned beam under the rigid-body inertia load.

    Load per length along j: q(x) = -rho A (aA_y + alpha3 x) = q0 + q1 x. Support reaction
    at A: -q0 L/2 - q1 L^2/6, so M(x) = -(q0 L/2 + q1 L^2/6) x + q0 x^2/2 + q1 x^3/6, and
    v'' = M/EI with v(0) = v(L) = 0 integrates term by term: for v'' = x^k,
    v(L/2) = ((L/2)^(k+2) - L^(k+2)/2) / ((k+1)(k+2)).
    """
    L2, L, w = mech.L2, mech.L3, mech.omega2
    th3 = np.arcsin(-L2 * np.sin(theta2) / L)
    om3 = -L2 * w * np.cos(theta2) / (L * np.cos(th3))
    al3 = (L2 * w**2 * np.sin(theta2) + L * om3**2 * np.sin(th3)) / (L * np.cos(th3))
    aAy = L2 * w**2 * (np.cos(theta2) * np.sin(th3) - np.sin(theta2) * np.cos(th3))
    q0, q1 = -mech.rho * mech.A * aAy, -mech.rho * mech.A * al3
    coeff = {1: -(q0 * L / 2 + q1 * L**2 / 6), 2: q0 / 2, 3: q1 / 6}
    return (
        sum(
            c * ((L / 2) ** (k + 2) - L ** (k + 2) / 2) / ((k + 1) * (k + 2))
            for k, c in coeff.items()
        )
        / mech.EI
    )


def test_quasi_static_limit_matches_the_continuous_beam():
    n, omega2 = 31, 1.0
    mech = flexmech.Mechanism(n_masses=n, omega2=omega2)
    ds = flexmech.simulate(omega2=omega2, n_masses=n, cycles=1)
    theta = np.radians(ds["crank_angle"].values)
    q = quasi_static_midpoint(mech, theta)
    err = np.abs(ds["midpoint_deflection"].values - q).max() / np.abs(q).max()
    # Expected error: the start from rest under a load growing at dq/dtheta(0) leaves a free
    # vibration of relative size c omega2/omega1, c = |dq/dtheta(0)|/max|q| (1.9 here), plus
    # the discretisation, bounded by 4x the relative error of omega1 at this n.
    fine = np.linspace(0, 2 * np.pi, 7201)
    qf = quasi_static_midpoint(mech, fine)
    c = abs(np.gradient(qf, fine)[0]) / np.abs(qf).max()
    disc = abs(lumped_frequencies(mech)[0] / mech.omega1 - 1)
    assert err <= c * omega2 / mech.omega1 + 4 * disc
    assert err < 0.01


def test_peak_deflection_grows_like_omega2_squared_far_below_omega1():
    peaks = {
        w: float(np.abs(flexmech.simulate(omega2=w, cycles=1)["midpoint_deflection"]).max())
        for w in (2.0, 4.0)
    }
    omega1 = flexmech.Mechanism().omega1
    # Loads scale as omega2^2; the start-up vibration adds a relative c omega2/omega1 (c = 1.9,
    # see above), so the ratio is 4 within 2 c (4 - 2)/omega1 = 2.4 %.
    assert peaks[4.0] / peaks[2.0] == pytest.approx(4.0, rel=2 * 1.9 * 2.0 / omega1)
    assert math.isclose(omega1, 315.305, rel_tol=1e-5)
