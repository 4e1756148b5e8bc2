"""The O(n) lumped model against its dense reference, the Green's matrix and the beam."""

import math

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from flexmech import Mechanism
from flexmech.core.beam import apply_T
from flexmech.core.slider_crank.coupler import A_INV2L, N_ACC, bending_moments
from flexmech.core.slider_crank.kinematics import rigid_joint_forces
from flexmech.model.lumped import (
    highest_frequency,
    lumped_frequencies,
    pinned_beam_frequencies,
    stations,
)
from flexmech.solve.drivers import case_constants, response
from flexmech.verification import reference


def kernel(mech, theta2, v, vd, nonlinear=True):
    return response(mech, theta2, v, vd, "nonlinear" if nonlinear else "linear")


def T_times(columns, l):
    """T applied to each column of (n, B) ``columns``, through the kernel's apply_T."""
    n, B = columns.shape
    work = np.zeros((2, n, B))
    work[0] = columns
    acc = np.zeros((N_ACC, B))
    acc[A_INV2L] = 0.5 / l
    apply_T(work, 0, 1, acc, A_INV2L, n)
    return work[1]


def moments_of(v, mech):
    """M_i = EI (d2v/dx2)_i through the kernel's difference operator."""
    n = v.size
    work = np.zeros((2, n, 1))
    work[1] = T_times(v[:, None], mech.L3 / (2 * n))
    acc = np.zeros((N_ACC, 1))
    acc[A_INV2L] = 0.5 / (mech.L3 / (2 * n))
    out = np.empty((n, 1))
    bending_moments(work, case_constants(mech), acc, out)
    return out[:, 0]


def modal_state(mech, rng):
    """A physical state: the first three beam modes with random amplitudes up to 1 % of L3,
    plus a little of every mode (1e-4), so no station is left out."""
    n, omega2 = mech.n_masses, mech.omega2
    shapes = np.sin(np.outer(stations(n, mech.L3) / mech.L3, np.pi * np.arange(1, 4)))
    v = 0.01 * mech.L3 * (shapes @ rng.uniform(-1, 1, 3) + 1e-4 * rng.normal(size=n))
    vd = 0.01 * mech.L3 * omega2 * (shapes @ rng.uniform(-1, 1, 3) + 1e-4 * rng.normal(size=n))
    return v, vd


@settings(max_examples=80, deadline=None)
@given(
    n=st.integers(1, 24),
    theta2=st.floats(0.0, 2 * math.pi),
    lam=st.floats(0.05, 0.9),
    mu=st.floats(0.01, 2.0),
    omega2=st.floats(1.0, 200.0),
    nonlinear=st.booleans(),
    seed=st.integers(0, 2**32 - 1),
    reach=st.one_of(st.just(0.0), st.floats(-0.95, 0.95)),
)
def test_fast_kernel_equals_dense_reference(n, theta2, lam, mu, omega2, nonlinear, seed, reach):
    """Two implementations of 2.65-2.85 agree to rounding: 1e-12 (~5000 ulps) of the largest
    term in the balance, the bending acceleration omega_max^2 |v| or the rigid-body
    L omega2^2 (observed: below 1e-13 over many hypothesis seeds); in-line, and with the
    slider's line offset by e (reach: e/L3 over its range 0.95 - lam, the reference's own
    loop closure L2 sin theta2 + L3 sin theta3 = e)."""
    offset = reach * max(0.0, 0.95 - lam)
    mech = Mechanism(
        n_masses=n, length_ratio=lam, offset_ratio=offset, mass_ratio=mu, omega2=omega2
    )
    v, vd = modal_state(mech, np.random.default_rng(seed))
    a_ref, f_ref = reference.accelerations(mech, theta2, v, vd, linear=not nonlinear)
    a, f = kernel(mech, theta2, v, vd, nonlinear)
    acc_scale = highest_frequency(mech) ** 2 * np.max(np.abs(v)) + (mech.L2 + mech.L3) * omega2**2
    assert np.max(np.abs(a - a_ref)) <= 1e-12 * acc_scale
    assert np.max(np.abs(f - np.array(f_ref))) <= 1e-12 * (mech.M3 + mech.M4) * acc_scale


@settings(max_examples=60, deadline=None)
@given(
    n=st.integers(1, 24),
    theta2=st.floats(0.0, 2 * math.pi),
    lam=st.floats(0.05, 0.9),
    omega2=st.floats(1.0, 200.0),
    zeta1=st.floats(0.0, 0.5),
    zeta_ratio=st.floats(0.0, 4.0),
    nonlinear=st.booleans(),
    seed=st.integers(0, 2**32 - 1),
)
@example(n=1, theta2=0.7, lam=0.5, omega2=50.0, zeta1=0.1, zeta_ratio=2.0, nonlinear=True, seed=1)
@example(n=2, theta2=2.1, lam=0.3, omega2=80.0, zeta1=0.02, zeta_ratio=1.0, nonlinear=True, seed=2)
@example(n=3, theta2=4.0, lam=0.6, omega2=20.0, zeta1=0.3, zeta_ratio=0.5, nonlinear=False, seed=3)
@example(n=64, theta2=1.3, lam=0.5, omega2=50.0, zeta1=0.05, zeta_ratio=3.0, nonlinear=True, seed=4)
def test_damped_fast_kernel_equals_dense_reference(
    n, theta2, lam, omega2, zeta1, zeta_ratio, nonlinear, seed
):
    """With Rayleigh damping the kernel (v'' -= (alpha + beta S) v' applied after the
    undamped solve, with two passes of T) and the reference (the damping force
    -m (alpha + beta S) v' put into every balance 2.73-2.78, with S = -EI (m G)^-1 K built
    densely from its own matrices) agree to rounding, accelerations and joint forces.

    alpha and beta are random through the damping ratios they give the pinned beam's
    modes 1 and 2 (zeta1 and zeta_ratio zeta1, Chopra sec. 11.4: alpha = 2 w1 w2
    (z1 w2 - z2 w1)/(w2^2 - w1^2), beta = 2 (z2 w2 - z1 w1)/(w2^2 - w1^2), clipped at 0),
    which keeps both terms at physical sizes for every n. Tolerance as in the undamped
    test, 1e-12 of the largest term in the balance, now including the damping terms
    alpha |v'| and beta omega_max^2 |v'| (observed: below 1e-15 over 60 random cases).
    """
    mech = Mechanism(n_masses=n, length_ratio=lam, omega2=omega2)
    w1, w2 = mech.omega1, 4 * mech.omega1
    z1, z2 = zeta1, zeta1 * zeta_ratio
    alpha = max(0.0, 2 * w1 * w2 * (z1 * w2 - z2 * w1) / (w2**2 - w1**2))
    beta = max(0.0, 2 * (z2 * w2 - z1 * w1) / (w2**2 - w1**2))
    mech = mech.replace(rayleigh_alpha=alpha, rayleigh_beta=beta)
    v, vd = modal_state(mech, np.random.default_rng(seed))
    a_ref, f_ref = reference.accelerations(mech, theta2, v, vd, linear=not nonlinear)
    a, f = kernel(mech, theta2, v, vd, nonlinear)
    w_max = highest_frequency(mech)
    vd_max = np.max(np.abs(vd))
    acc_scale = (
        w_max**2 * np.max(np.abs(v))
        + (mech.L2 + mech.L3) * omega2**2
        + (alpha + beta * w_max**2) * vd_max
    )
    assert np.max(np.abs(a - a_ref)) <= 1e-12 * acc_scale
    assert np.max(np.abs(f - np.array(f_ref))) <= 1e-12 * (mech.M3 + mech.M4) * acc_scale


def test_T_inverts_the_greens_matrix_of_the_pinned_beam():
    # G_ij = x_<(L3 - x_>)/L3 solves -w'' = delta with w(0) = w(L3) = 0 (docs/model.md).
    n, L3 = 7, 0.3048
    x = stations(n, L3)
    G = np.minimum.outer(x, x) * (L3 - np.maximum.outer(x, x)) / L3
    assert np.allclose(T_times(G, L3 / (2 * n)), np.eye(n), atol=1e-12)
    # x^T T = (L3/l) e_n^T: T applied to the linear function x leaves only the last row.
    Tx = T_times(x[:, None], L3 / (2 * n))[:, 0]
    assert np.allclose(Tx, np.r_[np.zeros(n - 1), 2 * n], atol=1e-9)


def test_difference_operator_is_exact_on_parabolas():
    # 2.82 is exact for quadratics: v = x (L3 - x) has v'' = -2 everywhere, and v = 0 at the pins.
    n, L3 = 9, 0.3048
    mech = Mechanism(n_masses=n, L3=L3)
    x = stations(n, L3)
    assert np.allclose(moments_of(x * (L3 - x), mech), -2.0 * mech.EI, rtol=1e-12)


def test_printed_interior_row_2_83_with_the_corrected_coefficient():
    # CONVENTIONS: EI/(4 l^2) (v_{i-1} - 2 v_i + v_{i+1}), end rows EI/l^2 (-v_1 + v_2/3).
    n = 6
    mech = Mechanism(n_masses=n)
    l = mech.L3 / (2 * n)
    v = np.arange(1.0, n + 1) ** 2
    out = moments_of(v, mech)
    EI = mech.EI
    assert out[0] == pytest.approx(EI / l**2 * (-v[0] + v[1] / 3))
    assert out[3] == pytest.approx(EI / (4 * l**2) * (v[2] - 2 * v[3] + v[4]))
    assert out[-1] == pytest.approx(EI / l**2 * (v[-2] / 3 - v[-1]))


@pytest.mark.parametrize("mode", [1, 2, 3])
def test_natural_frequencies_converge_to_the_pinned_beam_at_order_2(mode):
    ns = [8, 16, 32, 64]
    err = []
    for n in ns:
        mech = Mechanism(n_masses=n)
        err.append(
            abs(lumped_frequencies(mech)[mode - 1] / pinned_beam_frequencies(mech, mode)[-1] - 1)
        )
    orders = np.log2(np.array(err[:-1]) / np.array(err[1:]))
    assert np.all(np.diff(err) < 0)
    # Observed order on the finest pair: second-order difference operator (2.82).
    assert orders[-1] == pytest.approx(2.0, abs=0.05)


def test_first_frequency_of_the_thesis_coupler():
    # omega1 = pi^2 sqrt(EI/(rho A L3^4)) = 315.31 rad/s; n = 64 is within 0.02 %.
    mech = Mechanism(n_masses=64)
    assert lumped_frequencies(mech)[0] == pytest.approx(315.305, rel=2e-4)


@pytest.mark.parametrize("n", [1, 4, 9])
@pytest.mark.parametrize("theta2", [0.0, 0.9, 2.5, 4.0])
def test_rigid_state_forces_equal_newton_euler(n, theta2):
    """With v = dv = ddv = 0 the lumped balances 2.73-2.77 give the rigid-bar joint forces of
    Section 2.1.3, with the lumped bar's centroidal inertia sum m (x_j - L3/2)^2
    = M3 L3^2 (1 - 1/n^2)/12. (The flexible model itself is checked against these in the
    stiff limit, tests/test_limits.py.)"""
    mech = Mechanism(n_masses=n)
    zero = np.zeros(n)
    f = reference.joint_forces(mech, theta2, zero, zero, zero)
    IG = mech.M3 * mech.L3**2 * (1 - 1 / n**2) / 12
    rigid = rigid_joint_forces(theta2, mech.L2, mech.L3, mech.omega2, mech.M3, mech.M4, IG)
    assert np.allclose(f, rigid, rtol=1e-12, atol=1e-12 * np.max(np.abs(rigid)))
