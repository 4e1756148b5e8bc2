"""What Figures 3.1-3.15 show, read back from the figures: every curve's arrays, the axis
labels and their units, against the dataset the figure was drawn from.

The dataset is the Chapter 3 grid of ``config/config.yaml`` (Section 3.3.3: omega2 in
{40, 50, 60} rad/s, M4/M3 in {0.10, 0.25, 0.50}, L2/L3 in {0.3, 0.4, 0.5}), every case
that the figures draw, run at n = 3 and 24 samples a revolution to take about a second.
"""

import math
import re

import numpy as np
import pytest
import yaml

from flexmech.model.mechanism import Mechanism
from flexmech.plots.chapter3 import CHAPTER3, plot_histories, plot_mechanism
from flexmech.studies import grid as study
from flexmech.studies.config import validate_config

from .test_workflow import REPO

N = 3

#: Metres, seconds or degrees per unit of an axis label: a figure's numbers are the
#: dataset's SI values divided by these (the dataset stores m, s and degree).
PER_UNIT = {"m": 1.0, "mm": 1e-3, "s": 1.0, "degree": 1.0}

#: What an axis label names, and the dataset variable or coordinate it is.
QUANTITY = {
    "midpoint deflection": "midpoint_deflection",
    "time": "time",
    "crank angle": "crank_angle",
}


@pytest.fixture(scope="module")
def chapter3():
    config = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
    config["grid"]["n_masses"] = [N]
    config["figure_n_masses"] = N
    config["integration"]["samples_per_cycle"] = 24
    validate_config(config)
    return study.run(config)


def read_axis(label, ds, case):
    """The dataset values an axis label announces, in the label's unit."""
    match = re.fullmatch(r"(.+?)(?: v\(L3/2\)| t| \$\\theta_2\$)? \[(.+)\]", label)
    assert match, label
    name = QUANTITY[match.group(1)]
    da = ds[name].sel({k: v for k, v in case.items() if k in ds[name].dims})
    return da.values * (1.0 / PER_UNIT[match.group(2)]), ds[name].attrs["units"]


def curves(ax):
    """The curves of an axis; the last line is the zero line, checked here."""
    *lines, zero = ax.get_lines()
    assert list(zero.get_ydata()) == [0.0, 0.0]
    return lines


def value_of(label):
    """The case value a legend label names, e.g. 50 in '$\\omega_2$ = 50 rad/s'."""
    return float(re.search(r"= ([0-9.]+)", label).group(1))


@pytest.mark.parametrize("figure", [f for f in CHAPTER3 if f != "fig3_01"])
def test_every_curve_is_its_case_in_the_units_of_its_axes(chapter3, figure):
    spec = CHAPTER3[figure]
    fig = plot_histories(chapter3, spec, N)
    values = [None] if spec.vary is None else list(chapter3[spec.vary].values)
    assert len(values) == (1 if spec.vary is None else 3)
    main = fig.axes[0]
    assert main.get_xlabel() == "time t [s]"
    assert main.get_ylabel() == "midpoint deflection v(L3/2) [mm]"
    lines = curves(main)
    assert len(lines) == len(values)
    # When omega2 varies, the time panel is the window of the fastest crank's two turns.
    t_end = 2 * 2 * math.pi / max(values) if spec.vary == "omega2" else math.inf
    for line, value in zip(lines, values, strict=True):
        case = dict(spec.fixed, n_masses=N)
        if value is not None:
            assert value_of(line.get_label()) == value  # the curve named is the one drawn
            case[spec.vary] = value
        x, x_units = read_axis(main.get_xlabel(), chapter3, case)
        y, y_units = read_axis(main.get_ylabel(), chapter3, case)
        assert (x_units, y_units) == ("s", "m")
        keep = x <= t_end * (1 + 1e-12)
        np.testing.assert_allclose(line.get_xdata(), x[keep], rtol=1e-12, atol=0)
        np.testing.assert_allclose(line.get_ydata(), y[keep], rtol=1e-12, atol=0)
        # t = theta2/omega2 (docs/conventions.md, Section 2), independently of the dataset.
        omega2 = case["omega2"]
        theta = np.radians(chapter3["crank_angle"].values[keep])
        np.testing.assert_allclose(line.get_xdata(), theta / omega2, rtol=1e-12)
        # The deflection is millimetres: a few, as the thesis's figures (Section 3.3).
        assert 0.1 < np.abs(line.get_ydata()).max() < 10.0
    if spec.vary == "omega2":
        # The second panel: every curve over all its revolutions, against crank angle.
        assert len(fig.axes) == 2
        angle = fig.axes[1]
        assert angle.get_xlabel() == r"crank angle $\theta_2$ [degree]"
        assert angle.get_ylabel() == main.get_ylabel()
        for line, value in zip(curves(angle), values, strict=True):
            case = dict(spec.fixed, n_masses=N, omega2=value)
            x, _ = read_axis(angle.get_xlabel(), chapter3, case)
            y, _ = read_axis(angle.get_ylabel(), chapter3, case)
            assert value_of(line.get_label()) == value
            np.testing.assert_allclose(line.get_xdata(), x, rtol=1e-12, atol=0)
            np.testing.assert_allclose(line.get_ydata(), y, rtol=1e-12, atol=0)
            assert line.get_xdata()[-1] == 720.0  # two revolutions
        # The fastest crank fills the time window; the slowest turns 2 x 40/60 times in it.
        slow, *_, fast = lines
        assert slow.get_xdata()[-1] * 40.0 == pytest.approx(2 * 2 * math.pi * 40.0 / 60.0)
        assert fast.get_xdata()[-1] == pytest.approx(2 * 2 * math.pi / 60.0)
    else:
        # One crank speed: the top axis is the crank angle of the time below it.
        assert len(fig.axes) == 1
        (top,) = main.child_axes
        assert top.get_xlabel() == r"crank angle $\theta_2$ [degree]"
        fig.canvas.draw()
        t0, t1 = main.get_xlim()
        np.testing.assert_allclose(
            top.get_xlim(), np.degrees(np.array([t0, t1]) * spec.fixed["omega2"]), rtol=1e-9
        )


def test_a_failed_case_is_named_and_not_drawn(chapter3):
    spec = CHAPTER3["fig3_05"]  # omega2 varies at M4/M3 = 0.25, L2/L3 = 0.5
    ds = chapter3.copy(deep=True)
    case = dict(spec.fixed, n_masses=N, omega2=60.0)
    ds["status"].loc[case] = 1
    ds["failure_crank_angle"].loc[case] = 123.0
    fig = plot_histories(ds, spec, N)
    for ax in fig.axes:  # both panels: the failed case is a legend entry without data
        drawn = {line.get_label(): len(line.get_xdata()) for line in curves(ax)}
        assert drawn[r"$\omega_2$ = 40 rad/s"] > 0 and drawn[r"$\omega_2$ = 50 rad/s"] > 0
        failed = [k for k in drawn if "60 rad/s: failed at 123°" in k]
        assert len(failed) == 1 and drawn[failed[0]] == 0
        assert failed[0] in [t.get_text() for t in ax.get_legend().get_texts()]


def test_the_mechanism_is_drawn_to_its_lengths():
    mech = Mechanism()  # the thesis example: L3 = 0.3048 m, L2/L3 = 0.5 (Section 3.3.1)
    fig = plot_mechanism(mech, theta2_deg=60.0)
    ax = fig.axes[0]
    assert (ax.get_xlabel(), ax.get_ylabel()) == ("X [m]", "Y [m]")
    lines = {line.get_label(): line for line in ax.get_lines()}
    crank = np.column_stack(lines["crank 2 (rigid)"].get_data())
    coupler = np.column_stack(lines["coupler 3, undeformed"].get_data())
    elastic = np.column_stack(lines["coupler 3, elastic (deflection exaggerated)"].get_data())
    # O at the origin; A at L2 (cos 60°, sin 60°) with L2 = 0.1524 m.
    np.testing.assert_allclose(crank, [[0.0, 0.0], [0.0762, 0.1524 * math.sqrt(3) / 2]])
    # B on the slider's line Y = 0, at s4 = L2 cos θ2 + sqrt(L3² - (L2 sin θ2)²) (eq. 2.12
    # with 2.14): 0.0762 + sqrt(0.3048² - 0.13198²) = 0.35094 m.
    s4 = 0.0762 + math.sqrt(0.3048**2 - (0.1524 * math.sin(math.radians(60))) ** 2)
    assert s4 == pytest.approx(0.35094, abs=1e-5)
    np.testing.assert_allclose(coupler, [crank[1], [s4, 0.0]], atol=1e-15)
    assert math.dist(*coupler) == pytest.approx(0.3048, rel=1e-12)  # the coupler is L3
    # The elastic coupler joins A and B, bowed by the drawn 6 % of L3 at its middle.
    np.testing.assert_allclose(elastic[[0, -1]], coupler, atol=1e-15)
    chord = (coupler[1] - coupler[0]) / 0.3048
    normal = np.array([-chord[1], chord[0]])
    assert ((elastic - coupler[0]) @ normal).max() == pytest.approx(0.06 * 0.3048, rel=1e-3)
    (slider,) = ax.patches
    assert slider.get_x() + slider.get_width() / 2 == pytest.approx(s4, rel=1e-12)
    # The property table: M3 = rho b h L3 = 44.18 g, omega1 = 315.3 rad/s
    # (docs/conventions.md, Section 2, the thesis example).
    table = fig.axes[1].texts[0].get_text()
    assert "$L_3$ = 0.3048 m" in table
    assert "$M_3$ = $\\rho b h L_3$ = 44.18 g" in table
    assert "$\\omega_1$ = 315.3 rad/s" in table
