"""Parameters: thesis defaults, derived quantities by hand, and every rejected input."""

import math

import pytest

from flexmech import Mechanism, ParameterError


def test_defaults_are_the_thesis_example(thesis):
    # Çömen (2011), Section 3.3.1.
    assert (thesis.L3, thesis.length_ratio, thesis.mass_ratio) == (0.3048, 0.5, 0.25)
    assert (thesis.E, thesis.rho, thesis.b, thesis.h, thesis.omega2) == (
        6.9e10,
        2770.0,
        0.0254,
        0.00206,
        50.0,
    )


def test_derived_quantities_by_hand(thesis):
    # I = b h^3/12 = 0.0254 * 0.00206^3 / 12 = 1.85035e-11 m^4; A = 5.2324e-5 m^2.
    assert thesis.I == pytest.approx(1.850351e-11, rel=1e-6)
    assert thesis.A == pytest.approx(5.2324e-5, rel=1e-12)
    # EI = 6.9e10 * I = 1.27674 N m^2; M3 = rho A L3 = 2770 * 5.2324e-5 * 0.3048 = 0.0441769 kg.
    assert thesis.EI == pytest.approx(1.276742, rel=1e-6)
    assert thesis.M3 == pytest.approx(0.04417694, rel=1e-6)
    assert thesis.M4 == pytest.approx(0.25 * 0.04417694, rel=1e-6)
    assert thesis.L2 == pytest.approx(0.1524)
    # omega1 = pi^2 sqrt(EI/(rho A L3^4))
    #        = 9.8696 * sqrt(1.276742/(0.144937 * 0.0086309)) = 315.31 rad/s.
    assert thesis.omega1 == pytest.approx(315.305, rel=1e-5)
    assert thesis.cycle_time == pytest.approx(2 * math.pi / 50)


BAD = [
    ("L3", 0.0, "must be > 0"),
    ("L3", -0.3, "must be > 0"),
    ("L3", math.nan, "finite number"),
    ("E", math.inf, "finite number"),
    ("rho", "heavy", "finite number"),
    ("b", -1.0, "must be > 0"),
    ("h", 0.0, "must be > 0"),
    ("omega2", 0.0, "must be > 0"),
    ("mass_ratio", -0.1, "must be > 0"),
    ("length_ratio", 1.0, "must lie in (0, 1)"),
    ("length_ratio", 0.0, "must lie in (0, 1)"),
    ("length_ratio", 1.5, "must lie in (0, 1)"),
    ("n_masses", -1, "whole number >= 0"),
    ("n_masses", 2.5, "whole number >= 0"),
    ("n_masses", True, "whole number >= 0"),
]


@pytest.mark.parametrize("field, value, message", BAD)
def test_bad_values_are_rejected_naming_the_field(field, value, message):
    with pytest.raises(ParameterError) as err:
        Mechanism(**{field: value})
    text = str(err.value)
    assert text.startswith(f"{field} = ") and message in text and "\n" not in text


def test_whole_float_n_is_accepted_as_int():
    assert Mechanism(n_masses=9.0).n_masses == 9


def test_replace_rejects_unknown_fields(thesis):
    with pytest.raises(ParameterError, match="unknown mechanism parameter 'length'"):
        thesis.replace(length=1.0)
