"""Analytic limits of the flexible model: stiff, quasi-static, slow-speed scaling."""

import math

import numpy as np
import pytest

import flexmech
from flexmech.core.slider_crank.kinematics import rigid_joint_forces
from flexmech.io.case import JOINT_FORCES
from flexmech.model.lumped import stations
from flexmech.verification import galerkin, reference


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


def rigid_rates(mech, theta2):
    """(omega3, alpha3, aA_y) of the rigid linkage at theta2 (2.14, 2.19, 2.25, 2.70)."""
    L2, L, w = mech.L2, mech.L3, mech.omega2
    th3 = np.arcsin(-L2 * np.sin(theta2) / L)
    om3 = -L2 * w * np.cos(theta2) / (L * np.cos(th3))
    al3 = (L2 * w**2 * np.sin(theta2) + L * om3**2 * np.sin(th3)) / (L * np.cos(th3))
    aAy = L2 * w**2 * (np.cos(theta2) * np.sin(th3) - np.sin(theta2) * np.cos(th3))
    return om3, al3, aAy


def quasi_static_midpoint(mech, theta2):
    """Midpoint deflection of the continuous pinned beam under the rigid-body inertia load.

    Load per length along j: q(x) = -rho A (aA_y + alpha3 x) = q0 + q1 x. Support reaction
    at A: -q0 L/2 - q1 L^2/6, so M(x) = -(q0 L/2 + q1 L^2/6) x + q0 x^2/2 + q1 x^3/6, and
    v'' = M/EI with v(0) = v(L) = 0 integrates term by term: for v'' = x^k,
    v(L/2) = ((L/2)^(k+2) - L^(k+2)/2) / ((k+1)(k+2)).
    """
    L = mech.L3
    _, al3, aAy = rigid_rates(mech, theta2)
    q0, q1 = -mech.rho * mech.A * aAy, -mech.rho * mech.A * al3
    coeff = {1: -(q0 * L / 2 + q1 * L**2 / 6), 2: q0 / 2, 3: q1 / 6}
    return (
        sum(
            c * ((L / 2) ** (k + 2) - L ** (k + 2) / 2) / ((k + 1) * (k + 2))
            for k, c in coeff.items()
        )
        / mech.EI
    )


def periodic_derivatives(f, d):
    """First, second and third derivatives of the samples f (rows) of a periodic function
    on a uniform grid of spacing d, by central differences (error O(d^2))."""

    def r(k):
        return np.roll(f, -k, axis=0)

    return (
        (r(1) - r(-1)) / (2 * d),
        (r(1) - 2 * f + r(-1)) / d**2,
        (r(2) - 2 * r(1) + 2 * r(-1) - r(-2)) / (2 * d**3),
    )


def test_quasi_static_limit_matches_the_continuous_beam():
    """At omega2 = omega1/315 the midpoint follows the continuous beam's quasi-static
    deflection q(theta2) (``quasi_static_midpoint``), and its largest deviation from it,
    err = max|v_mid - q| / max|q| over the stored samples, is predicted to 1.6 %.

    Derivation. To zeroth order in the slowly varying coefficients the coupler is the
    beam at rest driven by its rigid transverse acceleration a_y = aA_y + alpha3 x (2.70
    at v = 0): v'' + S v = -a_y(t), S the lumped stiffness per mass. In its modes
    (S phi_k = omega_k^2 phi_k) the quasi-static response is s_k = -phi_k . a_y / omega_k^2,
    and from rest (2.84, 2.85) Duhamel's integral, integrated by parts, gives each modal
    coordinate as

        p_k = s_k - s_k''/omega_k^2 - (s_k(0) - s_k''(0)/omega_k^2) cos(omega_k t)
              - (s_k'(0) - s_k'''(0)/omega_k^2) sin(omega_k t)/omega_k + O(omega_k^-4)

    (time derivatives). Here s_k(0) = 0, as a_y vanishes at theta2 = 0. So

        v_mid - q = [sum_k phi_k(mid) s_k - q]                          (D, discretisation)
                    - sum_k phi_k(mid) s_k'(0) sin(omega_k t)/omega_k    (free vibration)
                    + r(t):

    D is the lumped static deflection against the continuous one (2.0e-3 of the peak at
    n = 31); the free vibration started from rest has relative size c omega2/omega1,
    c = |dq/dtheta2(0)|/max|q| = 1.9 (6.1e-3 of the peak). Both are computed below. The
    remainder r has two parts. R_slow, the next terms of the expansion: the steady part
    -s''/omega^2, of relative order (omega2/omega1)^2, and its start,
    sum_k |phi_k(mid)| [(max|s_k''| + |s_k''(0)|)/omega_k^2 + |s_k'''(0)|/omega_k^3]:
    3.4e-5 of the peak. R_axial, what the equation at rest leaves out: the axial force
    (slider and coupler inertia) and the coupler's rotation change omega_1^2 by the
    relative eps(theta2) = G_11/(EI (pi/L3)^4 L3/2) - omega3^2/omega_1^2 (G the
    geometric stiffness of the Galerkin model, ``verification.galerkin``, |eps| <= 4.9e-5
    here). That moves the quasi-static part by at most max|eps| of the peak and the
    first mode's free vibration (amplitude A_1) by the phase (omega_1/omega2)
    int_0^theta2 eps/2: R_axial = max|eps| + A_1 (omega_1/omega2) max|int eps/2| = 1.0e-4.
    RK4's error at the default step (omega_1 h ~ 1e-3) is below 1e-12. So at every
    sample |r| <= R_slow + R_axial = 1.3e-4 of the peak (observed: 5.2e-5), and as err
    and its prediction err_pred = max|D + free vibration| / max|q| are maxima over the
    same samples, |err - err_pred| <= 1.3e-4 too, against err = 8.1e-3 (observed 6e-6).
    """
    n, omega2 = 31, 1.0
    mech = flexmech.Mechanism(n_masses=n, omega2=omega2)
    ds = flexmech.simulate(omega2=omega2, n_masses=n, cycles=1)
    theta = np.radians(ds["crank_angle"].values)
    t = theta / omega2
    q = quasi_static_midpoint(mech, theta)
    peak = np.abs(q).max()
    err = np.abs(ds["midpoint_deflection"].values - q).max() / peak

    # Modes of the lumped coupler at rest, from the reference's dense S (not the kernel).
    S = reference.stiffness_per_mass(mech)
    omega_sq, shapes = np.linalg.eigh(0.5 * (S + S.T))
    omega = np.sqrt(omega_sq)
    at_mid = shapes[n // 2]  # n odd: the middle mass sits at L3/2
    x = stations(n, mech.L3)

    def modal_static(th):
        """s_k(theta2) = -phi_k . a_y / omega_k^2 [m], shape (len(th), n)."""
        _, al3, aAy = rigid_rates(mech, th)
        return -((aAy[:, None] + al3[:, None] * x) @ shapes) / omega_sq

    grid = np.arange(3600) * (2 * np.pi / 3600)
    d1, d2, d3 = periodic_derivatives(modal_static(grid), grid[1])
    d1, d2, d3 = d1 * omega2, d2 * omega2**2, d3 * omega2**3  # d/dtheta2 -> d/dt
    disc = modal_static(theta) @ at_mid - q
    free = -np.sin(np.outer(t, omega)) @ (at_mid * d1[0] / omega)
    predicted = disc + free
    err_pred = np.abs(predicted).max() / peak

    r_slow = (
        np.sum(
            np.abs(at_mid)
            * ((np.abs(d2).max(axis=0) + np.abs(d2[0])) / omega_sq + np.abs(d3[0]) / omega**3)
        )
        / peak
    )
    model = galerkin.GalerkinModel(mech, modes=1)
    om3 = rigid_rates(mech, grid)[0]
    G11 = np.array([model.coefficients(th)[1][0, 0] for th in grid])
    eps = G11 / (model.stiff[0] * mech.L3 / 2) - om3**2 / omega_sq[0]
    phase = (omega[0] / omega2) * np.cumsum(eps / 2) * grid[1]
    A1 = abs(at_mid[0] * d1[0, 0]) / omega[0] / peak
    r_axial = np.abs(eps).max() + A1 * np.abs(phase).max()
    r = ds["midpoint_deflection"].values - q - predicted
    assert np.abs(r).max() / peak <= r_slow + r_axial
    assert abs(err - err_pred) <= r_slow + r_axial


def test_peak_deflection_grows_like_omega2_squared_far_below_omega1():
    peaks = {
        w: float(np.abs(flexmech.simulate(omega2=w, cycles=1)["midpoint_deflection"]).max())
        for w in (2.0, 4.0)
    }
    omega1 = flexmech.Mechanism().omega1
    # Loads scale as omega2^2; the start-up vibration adds a relative c omega2/omega1 (c = 1.9,
    # test_quasi_static_limit_matches_the_continuous_beam), so the ratio is 4 within
    # 2 c (4 - 2)/omega1 = 2.4 %.
    assert peaks[4.0] / peaks[2.0] == pytest.approx(4.0, rel=2 * 1.9 * 2.0 / omega1)
    assert math.isclose(omega1, 315.305, rel_tol=1e-5)
