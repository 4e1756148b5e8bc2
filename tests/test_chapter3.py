"""The thesis's own claims of Section 3.3, as tests on the Chapter 3 dataset."""

import pytest
import yaml

from flexmech.studies import grid as study
from flexmech.studies.config import validate_config

from .test_workflow import REPO


@pytest.fixture(scope="module")
def peaks():
    config = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
    validate_config(config)
    ds = study.run(config)
    return abs(ds["midpoint_deflection"]).max("crank_angle").sel(n_masses=config["figure_n_masses"])


def test_peak_deflection_grows_with_crank_speed(peaks):
    # 3.3.3: "the absolute values of the elastic deflections ... increase when the angular
    # velocity of crank increases", for every mass and length ratio of the grid.
    assert bool((peaks.diff("omega2") > 0).all())


def test_peak_deflection_grows_with_length_ratio(peaks):
    # 3.3.4: deflections increase with L2/L3, for every speed and mass ratio.
    assert bool((peaks.diff("length_ratio") > 0).all())


def test_slider_mass_changes_the_peak_little(peaks):
    # 3.3.2: "mass of the slider does not affect the deflection of the coupler excessively".
    # Quantified: across M4/M3 = 0.10..0.50 the peak varies by less than 10 % of its mean
    # anywhere on the grid, and by less than 3 % at the example speed of 50 rad/s.
    spread = (peaks.max("mass_ratio") - peaks.min("mass_ratio")) / peaks.mean("mass_ratio")
    assert float(spread.max()) < 0.10
    assert float(spread.sel(omega2=50.0).max()) < 0.03
    # The heavier slider pulls harder at theta2 = 0 (CONVENTIONS: tension stiffens), so the
    # peak falls, never rises, with M4/M3.
    assert bool((peaks.diff("mass_ratio") < 0).all())
