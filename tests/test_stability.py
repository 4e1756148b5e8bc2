"""Floquet stability: the method on the Mathieu equation, limits, two implementations."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from flexmech import Mechanism
from flexmech.cli import main
from flexmech.io.storage import read_dataset
from flexmech.model.lumped import lumped_frequencies
from flexmech.solve import floquet as st
from flexmech.studies import stability

TOL = st.STABILITY_TOL


def largest(phi):
    return float(np.abs(st.multipliers(phi))[0])


# Transition curves of x'' + (delta + eps cos t) x = 0 for small eps (Nayfeh & Mook 1979,
# Nonlinear Oscillations, sec. 5.2; Kovacic, Rand & Sah 2018, Appl. Mech. Rev. 70, 020802):
# first tongue delta = 1/4 -+ eps/2 - eps^2/8 + O(eps^3), second
# 1 - eps^2/12 < delta < 1 + 5 eps^2/12 + O(eps^4). At eps = 0.1 the first is
# (0.1988, 0.2988); at eps = 0.4 the second is (0.9867, 1.0665) (the eps^4 terms,
# 5 eps^4/3456 and -763 eps^4/110592, move them by 4e-5 and 2e-4; the first tongue's
# eps^3 term is 3e-5). Every point below is at least 0.0037 inside or outside.
MATHIEU_POINTS = [
    (0.25, 0.1, True),
    (0.21, 0.1, True),
    (0.295, 0.1, True),
    (0.19, 0.1, False),
    (0.305, 0.1, False),
    (0.17, 0.1, False),
    (0.33, 0.1, False),
    (1.0, 0.4, True),
    (0.995, 0.4, True),
    (1.06, 0.4, True),
    (0.975, 0.4, False),
    (1.075, 0.4, False),
    (2.0, 0.0, False),
]
#: Steps of the charts' monodromy on the Mathieu equation: omega h = 0.016 for the mode
#: near delta = 1, as the first mode of the example's chart (omega1 h = 0.016, n = 9).
MATHIEU_STEPS = 400


def mathieu_reference(delta, eps, steps):
    """|mu|max of the Mathieu monodromy by DOP853 at rtol 1e-11, and the leading term of
    the trapezoidal rule's error in it at ``steps`` steps.

    The trapezoidal rule's local error on y' = A(t) y is y_num(t + h) - y(t + h) =
    (h^3/12) y'''(t) + O(h^4), y''' = M y with M = A'' + 2 A' A + A A' + A^3, so over the
    period Phi_h - Phi = E + O(h^4), E = (h^2/12) Phi int_0^T Y(s)^-1 M(s) Y(s) ds (Y the
    fundamental matrix), and the multiplier moves by w E v / (w v) (w, v its left and
    right eigenvectors: first-order perturbation). Both integrals in one solve_ivp.
    """

    def A(t):
        return np.array([[0.0, 1.0], [-(delta + eps * math.cos(t)), 0.0]])

    def M(t):
        a, a1 = A(t), np.array([[0.0, 0.0], [eps * math.sin(t), 0.0]])
        a2 = np.array([[0.0, 0.0], [eps * math.cos(t), 0.0]])
        return a2 + 2 * a1 @ a + a @ a1 + a @ a @ a

    def f(t, y):
        Y = y[:4].reshape(2, 2)
        return np.concatenate([(A(t) @ Y).ravel(), (np.linalg.solve(Y, M(t) @ Y)).ravel()])

    start = np.concatenate([np.eye(2).ravel(), np.zeros(4)])
    sol = solve_ivp(f, (0, 2 * math.pi), start, method="DOP853", rtol=1e-11, atol=1e-13)
    phi, integral = sol.y[:4, -1].reshape(2, 2), sol.y[4:, -1].reshape(2, 2)
    E = (2 * math.pi / steps) ** 2 / 12 * phi @ integral
    mu, right = np.linalg.eig(phi)
    left = np.linalg.inv(right)  # its rows are the left eigenvectors, w v = 1
    k = int(np.argmax(np.abs(mu)))
    return abs(mu[k]), abs(mu[k] + left[k] @ E @ right[:, k]) - abs(mu[k])


@pytest.mark.parametrize("delta, eps, unstable", MATHIEU_POINTS)
def test_the_charts_monodromy_has_the_mathieu_tongues(delta, eps, unstable):
    """The monodromy the stability charts use (generalized-alpha kernel at rho_inf = 1,
    2n + 1 runs and their differences: ``floquet.mathieu_trapezoidal_monodromy``) on the
    Mathieu equation, against the tongues and an independent DOP853 integration.

    Unstable points: the modulus differs from DOP853's by the trapezoidal rule's own
    leading error term (``mathieu_reference``), to 5 % of that term: what it leaves out,
    the O(h^4) error and the second-order perturbation of the multiplier, was at most
    0.6 % of it at these points (0.3 % away from the boundaries). Stable points: the
    multipliers stay on the unit circle, to the 1e-9 of DOP853 and rounding: the
    trapezoidal step's determinant is (1 + h^2 p_k/4)/(1 + h^2 p_(k+1)/4) for
    p = delta + eps cos t, which telescopes to det Phi_h = 1 over a period, and a complex
    pair with product 1 lies on the circle.
    """
    exact, leading = mathieu_reference(delta, eps, MATHIEU_STEPS)
    assert (exact > 1 + TOL) == unstable
    got = largest(st.mathieu_trapezoidal_monodromy(delta, eps, MATHIEU_STEPS))
    assert (got > 1 + TOL) == unstable
    if unstable:
        assert abs((got - exact) - leading) <= 0.05 * abs(leading)
    else:
        assert abs(got - 1) <= 1e-9 and abs(exact - 1) <= 1e-9


def test_mathieu_without_forcing_rotates_by_the_natural_frequency():
    # eps = 0: x = cos(sqrt(delta) t); over 2 pi the multipliers are exp(+-i 2 pi sqrt(delta)).
    mu = st.multipliers(st.mathieu_monodromy(0.3, 0.0))
    assert np.allclose(np.abs(mu), 1.0, atol=1e-10)
    expected = np.angle(np.exp(2j * math.pi * math.sqrt(0.3) * np.array([1, -1])))
    assert np.allclose(sorted(np.angle(mu)), sorted(expected), atol=1e-8)


def test_kernel_monodromy_equals_the_numpy_one():
    # Lockstep columns in the kernel against RK4 on the matrix ODE with A(t) assembled from
    # single evaluations: the same scheme, so they agree to rounding.
    mech = Mechanism(n_masses=4, omega2=80.0)
    steps = 720
    phi = st.monodromy(mech, steps, method="rk4")
    ref = st.floquet_of(lambda t: st.state_matrix(mech, mech.omega2 * t), mech.cycle_time, steps, 8)
    assert np.allclose(phi, ref, rtol=0, atol=1e-9 * np.abs(ref).max())


def test_slow_crank_leaves_the_free_vibration_on_the_unit_circle():
    # omega2 -> 0: the coefficients hardly vary over a mode's period, and the multipliers
    # tend to exp(+-i omega_k T) of the coupler at rest, |mu| = 1 (the trapezoidal rule
    # keeps every undamped mode on the circle).
    mech = Mechanism(n_masses=3, omega2=0.5)
    mu = st.multipliers(st.monodromy(mech))
    assert np.all(np.abs(np.abs(mu) - 1) < TOL)
    # The first mode's angle: omega_1 T mod 2 pi, within the parametric shift
    # ~ (omega2/omega1)^2 omega1 T = 0.01 rad and RK4's phase error (0.012 rad here; the
    # trapezoidal rule's second-order phase error is far larger at this step).
    mu = st.multipliers(st.monodromy(mech, method="rk4"))
    w1 = lumped_frequencies(mech)[0] * mech.cycle_time
    angles = np.angle(mu)
    target = math.remainder(w1, 2 * math.pi)
    assert np.min(np.abs(np.angle(np.exp(1j * (angles - target))))) < 0.05


def test_the_thesis_example_is_stable_and_resonance_near_omega1_is_not():
    assert largest(st.monodromy(Mechanism())) <= 1 + TOL
    # Principal parametric resonance of the first mode: the coefficients vary at 2 omega2,
    # so 2 omega2 near 2 omega1 (omega2 ~ omega1 = 315 rad/s) is unstable.
    assert largest(st.monodromy(Mechanism(omega2=300.0))) > 2.0


def test_command_line_stability(tmp_path, capsys):
    out = tmp_path / "f.nc"
    assert (
        main(
            [
                "stability",
                "--omega2",
                "50",
                "--mass-ratio",
                "0.25",
                "--length-ratio",
                "0.5",
                "--n-masses",
                "9",
                "--output",
                str(out),
            ]
        )
        == 0
    )
    assert "(stable)" in capsys.readouterr().out
    ds = read_dataset(out)
    assert ds.sizes["multiplier"] == 18
    mod = np.hypot(ds["floquet_multiplier_real"], ds["floquet_multiplier_imag"])
    assert np.allclose(mod, ds["floquet_multiplier_modulus"])
    assert float(ds["largest_floquet_modulus"]) == pytest.approx(float(mod.max()))
    assert ds.attrs["stable"] == 1


def test_a_sweep_can_store_the_largest_modulus():
    from flexmech.studies import sweep

    sw = sweep.Sweep("s", axes={"omega2": [50.0, 300.0], "n_masses": [5]}, stability=True)
    ds = sweep.run_summary(sw, 0, 2)
    assert float(ds["largest_floquet_modulus"][0]) <= 1 + TOL
    assert float(ds["largest_floquet_modulus"][1]) > 2.0


def test_axial_load_chart_sets_the_mass_ratio_for_the_load():
    ds = stability.chart(
        "a", {"speed_ratio": [0.2], "length_ratio": [0.5], "axial_load": [0.3], "n_masses": 3}, {}
    )
    mech = Mechanism(n_masses=3)
    omega2 = 0.2 * mech.omega1
    m4 = 0.3 * math.pi**2 * mech.EI / mech.L3**2 / (mech.L2 * omega2**2)
    assert stability.axial_load_parameter(
        mech.replace(omega2=omega2, mass_ratio=m4 / mech.M3)
    ) == pytest.approx(0.3)
    assert ds["largest_floquet_modulus"].shape == (1, 1, 1)


def test_default_monodromy_step_never_falls_below_the_implicit_minimum():
    # n = 3 at omega2 = 2 omega1: 4x the RK4 default is 32 steps per revolution, below the
    # 36 the trapezoidal rule's crank-angle terms need; the default must take the larger.
    mech = Mechanism(n_masses=3)
    phi = st.monodromy(mech.replace(omega2=2.0 * mech.omega1))
    assert phi.shape == (6, 6) and np.all(np.isfinite(phi))
