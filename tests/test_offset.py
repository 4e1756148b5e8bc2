"""The slider-crank with an offset e of the slider's line (``offset_ratio`` = e/L3).

The kinematics (loop closure, rates by finite differences) and the kernels against the dense
references with an offset are in ``test_kinematics``, ``test_lumped`` and
``test_foreshortening``; here: the geometry's rule at every entry point, the offset
through sweeps and datasets, and an independent finite-element check.
"""

import copy
import math

import numpy as np
import pytest

import flexmech
from flexmech.cli import main
from flexmech.errors import ParameterError
from flexmech.studies import sweep
from flexmech.studies.config import validate_config
from flexmech.verification import fe

from .test_workflow import reduced_config


@pytest.mark.parametrize("offset", [0.6, -0.6, 0.75])
def test_a_crank_that_cannot_turn_fully_is_refused_naming_the_crank_angles(offset):
    # With L2/L3 = 0.5 the coupler reaches the line Y = e only where |e/L3 - 0.5 sin theta2|
    # <= 1; for e/L3 = 0.6 that fails where sin theta2 < -0.8, i.e. theta2 in
    # (180 + 53.13, 360 - 53.13) = (233.1, 306.9) degrees (to the 4 digits printed, so
    # |e/L3 - 0.5 sin| = 1 at the edges to 1e-3); mirrored (e < 0) about 90.
    with pytest.raises(ParameterError) as exc:
        flexmech.Mechanism(length_ratio=0.5, offset_ratio=offset)
    message = str(exc.value)
    assert "\n" not in message and "L2 + |e| < L3" in message
    assert f"e/L3 = {offset:g}" in message and "cannot turn its crank" in message
    lo, hi = (
        float(x) for x in message.split("crank angles ")[1].split(" degrees")[0].split(" to ")
    )
    for edge in (lo, hi):  # the coupler is just perpendicular to the line there
        assert abs(offset - 0.5 * math.sin(math.radians(edge))) == pytest.approx(1.0, abs=1e-3)
    mid = math.radians(0.5 * (lo + hi))
    assert abs(offset - 0.5 * math.sin(mid)) > 1.0


def test_the_toggle_is_refused_with_its_crank_angle():
    # L2 + e = L3 exactly: at theta2 = 270 degrees the coupler stands on the slider's line.
    with pytest.raises(ParameterError, match="a toggle\\) at crank angle 270 degrees"):
        flexmech.Mechanism(length_ratio=0.5, offset_ratio=0.5)
    with pytest.raises(ParameterError, match="at crank angle 90 degrees"):
        flexmech.Mechanism(length_ratio=0.25, offset_ratio=-0.75)


def test_the_command_line_refuses_it_in_one_line(tmp_path, capsys):
    status = main(["simulate", "--offset-ratio", "0.6", "--output", str(tmp_path / "x.nc")])
    err = capsys.readouterr().err
    assert status == 2 and err.count("\n") == 1 and "Traceback" not in err
    assert "cannot turn its crank" in err and not (tmp_path / "x.nc").exists()


def test_the_config_refuses_it_before_anything_runs():
    config = reduced_config()
    config["mechanism"]["offset_ratio"] = 0.6
    with pytest.raises(ParameterError, match="config key .*cannot turn its crank"):
        validate_config(config)
    # Each axis value is allowed with the others at their defaults, the corner is not:
    # L2/L3 = 0.5 with e/L3 = 0.55.
    config = reduced_config()
    config["sweeps"] = {
        "offset": {"parameters": {"length_ratio": [0.3, 0.5], "offset_ratio": [0.0, -0.55]}}
    }
    config["mechanism"]["offset_ratio"] = 0.0
    ok = copy.deepcopy(config)
    ok["sweeps"]["offset"]["parameters"]["offset_ratio"] = [0.0, -0.45]
    validate_config(ok)
    with pytest.raises(ParameterError, match="config key sweeps.offset: .*e/L3 = -0.55"):
        validate_config(config)


def test_a_sweep_over_the_offset_keeps_the_in_line_cases_bit_for_bit():
    common = dict(mechanism={"n_masses": 5}, cycles=0.5)
    plain = sweep.Sweep(name="plain", axes={"omega2": [40.0, 50.0]}, **common)
    offset = sweep.Sweep(
        name="offset", axes={"omega2": [40.0, 50.0], "offset_ratio": [0.0, 0.25]}, **common
    )
    a = sweep.run_summary(plain, 0, plain.n_cases)
    b = sweep.run_summary(offset, 0, offset.n_cases)
    assert b["offset_ratio"].attrs["units"] == "1"
    inline = b.where(b["offset_ratio"] == 0.0, drop=True)
    shifted = b.where(b["offset_ratio"] == 0.25, drop=True)
    for name in ("peak_midpoint_deflection", "rms_midpoint_deflection", "peak_joint_force_B"):
        assert np.array_equal(inline[name].values, a[name].values), name
        assert not np.allclose(shifted[name].values, a[name].values, rtol=1e-3), name
    # Each offset case is the one-case run of the same mechanism, to rounding.
    c = shifted.isel(case=1)
    steps = int(c["steps_per_cycle"])
    one = flexmech.simulate(
        omega2=50.0,
        offset_ratio=0.25,
        n_masses=5,
        cycles=0.5,
        steps_per_cycle=steps,
        samples_per_cycle=steps,
    )
    peak = np.abs(one["midpoint_deflection"].values).max()
    assert float(c["peak_midpoint_deflection"]) == pytest.approx(peak, rel=1e-12)


def test_a_case_records_its_offset_and_the_command_line_runs_it(tmp_path):
    ds = flexmech.simulate(offset_ratio=-0.2, cycles=0.5)
    assert float(ds["slider_offset"]) == pytest.approx(-0.2 * 0.3048)
    assert ds["slider_offset"].attrs["units"] == "m"
    assert float(flexmech.simulate(cycles=0.5)["slider_offset"]) == 0.0
    out = tmp_path / "e.nc"
    assert main(["simulate", "--offset-ratio", "-0.2", "--cycles", "0.5", "-o", str(out)]) == 0
    got = flexmech.io.storage.read_dataset(out)
    assert np.array_equal(got["midpoint_deflection"].values, ds["midpoint_deflection"].values)


@pytest.mark.slow
@pytest.mark.parametrize("offset", [0.2, -0.2])
def test_the_offset_linkage_agrees_with_the_fe_beam(offset):
    # The FE model (flexmech.verification.fe, Exudyn's ANCF cables) knows the offset only
    # as geometry: the slider's node held on the line Y = e, the coupler assembled on it.
    # The foreshortening model's n -> infinity limit (Richardson on n = 31, 63) must lie
    # within the bound of issue 11, 0.2 % RMS of the peak over the second revolution, as
    # in-line (0.072 %, docs/validation.md); the thesis model, without the chord's
    # shortening, some 3 % away as in-line (2.94 %).
    _, v_fe = fe.fe_midpoint(flexmech.Mechanism(offset_ratio=offset), n_elements=16)
    ratio = (63 - 0.5) / (31 - 0.5)  # mass spacing L3/n, as studies/validation.py
    last = slice(360, None)
    gaps = {}
    for model in ("foreshortening", "nonlinear"):
        v31, v63 = (
            flexmech.simulate(n_masses=n, offset_ratio=offset, model=model)[
                "midpoint_deflection"
            ].values
            for n in (31, 63)
        )
        limit = v63 + (v63 - v31) / (ratio**2 - 1)
        d = limit[last] - v_fe[last]
        gaps[model] = np.sqrt(np.mean(d**2)) / np.abs(v_fe[last]).max()
    assert gaps["foreshortening"] <= 0.002
    assert gaps["nonlinear"] > 0.01
