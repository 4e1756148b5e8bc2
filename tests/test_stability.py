"""Floquet stability: the method on the Mathieu equation, limits, two implementations."""

import math

import numpy as np
import pytest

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
# first tongue delta = 1/4 -+ eps/2 + O(eps^2), second 1 - eps^2/12 < delta < 1 + 5 eps^2/12.
@pytest.mark.parametrize(
    "delta, eps, unstable",
    [
        (0.25, 0.1, True),
        (0.25 - 0.03, 0.1, True),
        (0.25 + 0.03, 0.1, True),
        (0.25 - 0.08, 0.1, False),
        (0.25 + 0.08, 0.1, False),
        (1.02, 0.4, True),
        (1.0 - 0.4**2 / 12 - 0.03, 0.4, False),
        (1.0 + 5 * 0.4**2 / 12 + 0.03, 0.4, False),
        (2.0, 0.0, False),
    ],
)
def test_mathieu_stability_chart(delta, eps, unstable):
    assert (largest(st.mathieu_monodromy(delta, eps)) > 1 + TOL) == unstable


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
