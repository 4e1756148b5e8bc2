"""The four-bar study of the workflow: the boundaries its design map draws, what its figures
show (read back from the figures against the geometry and the dataset), and its config.

The boundaries are Grashof's rule worked by hand. With L3 = 1, L2 = 0.3, L1 = 1.2, the
crank is the shortest link, and the crank turns fully while s + l <= p + q: for L4 < 1.2,
0.3 + 1.2 <= 1 + L4, so L4 >= 0.5; for L4 > 1.2, 0.3 + L4 <= 1.2 + 1, so L4 <= 1.9. Over
L1 with L4 = 0.9: the ground is the shortest for L1 < 0.3, a double-crank while
L1 + 1 <= 0.3 + 0.9 (L1 <= 0.2); the crank is for L1 > 0.3, a crank-rocker while
0.3 + 1 <= L1 + 0.9 (L1 >= 0.4) and 0.3 + L1 <= 1 + 0.9 (L1 <= 1.6).
"""

import copy
import math

import numpy as np
import pytest
import yaml

from flexmech.errors import ParameterError
from flexmech.model.four_bar import FourBar
from flexmech.model.mechanism import Mechanism
from flexmech.plots.chapter3 import plot_mechanism
from flexmech.plots.four_bar import plot_four_bar, plot_four_bar_histories
from flexmech.plots.maps import plot_design_map
from flexmech.studies.config import validate_config
from flexmech.studies.four_bar import study_histories, study_mechanism
from flexmech.studies.sweep import Sweep, geometry_bands, run_summary, sweep_attributes

from .test_workflow import REPO


def four_bar_summary(axes):
    sweep = Sweep("fb", axes=axes, linkage="four-bar")
    summary = run_summary(sweep, 0, sweep.n_cases)
    summary.attrs.update(sweep_attributes(sweep))
    return summary


@pytest.fixture(scope="module")
def rocker_map():
    return four_bar_summary(
        {"omega2": [30.0, 60.0], "rocker_ratio": [0.6, 1.2, 1.8], "n_masses": [3]}
    )


def test_the_rocker_bands_are_grashofs_by_hand(rocker_map):
    bands = geometry_bands(rocker_map, "rocker_ratio", 0.2, 2.4)
    assert [b[2] for b in bands] == ["no full turn", "crank-rocker", "no full turn"]
    # To 1e-11: the model takes a cosine within TOGGLE_TOL = 1e-12 of +-1 as a toggle.
    np.testing.assert_allclose([b[1] for b in bands[:-1]], [0.5, 1.9], atol=1e-11)


def test_the_ground_bands_are_grashofs_by_hand(rocker_map):
    summary = four_bar_summary({"omega2": [30.0], "ground_ratio": [0.5, 1.0], "n_masses": [3]})
    bands = geometry_bands(summary, "ground_ratio", 0.05, 2.0)
    assert [b[2] for b in bands] == [
        "double-crank",
        "no full turn",
        "crank-rocker",
        "no full turn",
    ]
    np.testing.assert_allclose([b[1] for b in bands[:-1]], [0.2, 0.4, 1.6], atol=1e-11)


def test_the_design_map_shows_the_summary_and_the_boundaries(rocker_map):
    fig = plot_design_map(rocker_map, "fb")
    ax = fig.axes[0]
    assert ax.get_ylabel() == "length ratio $L_4/L_3$"
    assert ax.get_xlabel() == "" and fig.axes[1].get_xlabel() != ""  # shared x, lower row
    # The coloured cells are the peaks of the summary, in mm, on (L4/L3, omega2).
    (mesh,) = ax.collections
    peaks = rocker_map["peak_midpoint_deflection"].values.reshape(2, 3).T * 1e3
    np.testing.assert_allclose(np.ma.getdata(mesh.get_array()).reshape(3, 2), peaks)
    dashed = sorted(line.get_ydata()[0] for line in ax.get_lines() if line.get_linestyle() == "--")
    np.testing.assert_allclose(dashed, [0.5, 1.9], atol=1e-11)
    low, high = ax.get_ylim()
    assert low < 0.5 and high > 1.9  # both boundaries are in view


@pytest.fixture(scope="module")
def study_config():
    config = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
    config["four_bar"].update(speeds=[40.0, 60.0], n_masses=3, cycles=1.0)
    return validate_config(config)


@pytest.mark.parametrize(
    "rocker_n_masses, rocker", [(0, "rocker 4 (rigid)"), (3, "rocker 4, undeformed")]
)
def test_the_four_bar_is_drawn_to_its_lengths(study_config, rocker_n_masses, rocker):
    mech = study_mechanism(study_config).replace(rocker_n_masses=rocker_n_masses)
    assert isinstance(mech, FourBar) and mech.lengths[3] == pytest.approx(0.9 * 0.3048)
    fig = plot_four_bar(mech, theta2_deg=60.0)
    ax = fig.axes[0]
    lines = {line.get_label(): np.column_stack(line.get_data()) for line in ax.get_lines()}
    crank, coupler = lines["crank 2 (rigid)"], lines["coupler 3, undeformed"]
    rocker, ground = lines[rocker], lines["ground 1"]
    L3 = 0.3048
    # O2 at the origin, O4 at (L1, 0), A at L2 (cos 60°, sin 60°); the loop closes at B:
    # |AB| = L3 and |O4 B| = L4, with B above the ground (the open branch, crank up).
    np.testing.assert_allclose(ground, [[0, 0], [1.2 * L3, 0]], atol=1e-15)
    np.testing.assert_allclose(crank[1], 0.3 * L3 * np.array([0.5, math.sqrt(3) / 2]))
    np.testing.assert_allclose(coupler[0], crank[1])
    np.testing.assert_allclose(rocker[0], ground[1])
    np.testing.assert_allclose(rocker[1], coupler[1])
    assert math.dist(*coupler) == pytest.approx(L3, rel=1e-12)
    assert math.dist(*rocker) == pytest.approx(0.9 * L3, rel=1e-12)
    assert coupler[1][1] > 0
    table = fig.axes[1].texts[0].get_text()
    assert "$L_4$ = 0.9 $L_3$ = 0.2743 m (rocker)" in table
    assert "crank-rocker" in ax.get_title()


def test_the_offset_slider_is_drawn_on_its_line():
    # e = 0.1 L3: B on Y = e, so L2 sin 60° + L3 sin theta3 = e (docs/conventions.md).
    mech = Mechanism(offset_ratio=0.1)
    ax = plot_mechanism(mech, theta2_deg=60.0).axes[0]
    lines = {line.get_label(): np.column_stack(line.get_data()) for line in ax.get_lines()}
    B = lines["coupler 3, undeformed"][1]
    assert B[1] == pytest.approx(0.1 * mech.L3, rel=1e-12)
    (slider,) = ax.patches
    assert slider.get_y() + slider.get_height() / 2 == pytest.approx(B[1], rel=1e-12)


def test_the_midpoint_figure_is_the_dataset(study_config):
    # config/config.yaml's study: the rocker elastic (31 masses), so two panels.
    ds = study_histories(study_config)
    assert ds.sizes["case"] == 2 and ds.attrs["linkage"] == "four-bar"
    assert ds.sizes["rocker_station"] == 31
    axes = plot_four_bar_histories(ds).axes
    panels = [
        ("coupler midpoint deflection v(L3/2) [mm]", "midpoint_deflection"),
        ("rocker midpoint deflection w(L4/2) [mm]", "rocker_midpoint_deflection"),
    ]
    assert len(axes) == 2
    for ax, (ylabel, var) in zip(axes, panels, strict=True):
        assert ax.get_ylabel() == ylabel
        assert ax.get_xlabel() == r"crank angle $\theta_2$ [degree]"
        *curves, zero = ax.get_lines()
        assert list(zero.get_ydata()) == [0.0, 0.0]
        for line, case in zip(curves, ds["case"].values, strict=True):
            one = ds.sel(case=case)
            assert line.get_label() == rf"$\omega_2$ = {float(one['omega2']):g} rad/s"
            np.testing.assert_array_equal(line.get_xdata(), one["crank_angle"].values)
            np.testing.assert_array_equal(line.get_ydata(), 1e3 * one[var].values)


@pytest.mark.parametrize(
    "change, message",
    [
        (
            {"rocker_ratio": 2.0},
            "config key four_bar: the four-bar with L1/L3 = 1.2, L2/L3 = 0.3, L4/L3 = 2",
        ),
        ({"branch": "up"}, "config key four_bar.branch: 'up' is not one of"),
        ({"speeds": [0.0]}, "config key four_bar: "),
    ],
)
def test_a_bad_study_is_refused_in_one_line(study_config, change, message):
    config = copy.deepcopy(study_config)
    config["four_bar"].update(change)
    with pytest.raises(ParameterError) as err:
        validate_config(config)
    assert str(err.value).startswith(message) and "\n" not in str(err.value)


def test_a_map_needs_a_geometry_axis(study_config):
    config = copy.deepcopy(study_config)
    for key in ("rocker_ratio", "ground_ratio", "length_ratio"):
        del config["sweeps"]["four_bar"]["parameters"][key]
    with pytest.raises(ParameterError, match="sweeps.four_bar.map: true is not allowed"):
        validate_config(config)
