"""The one-case API and the command line: the dataset contract, settings, errors."""

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

import flexmech
from flexmech import DatasetError, ParameterError, Settings
from flexmech.cli import main
from flexmech.io.storage import read_dataset

FLEXMECH = str(Path(sys.executable).with_name("flexmech"))


def test_dataset_follows_the_contract():
    ds = flexmech.simulate(n_masses=6, cycles=1.5, samples_per_cycle=120)
    assert ds["crank_angle"].values[0] == 0.0 and ds["crank_angle"].values[-1] == 540.0
    assert ds.sizes == {"crank_angle": 181, "station": 6}
    assert np.allclose(ds["time"], np.radians(ds["crank_angle"]) / 50.0, rtol=1e-15)
    # x_i = (2i - 1) L3 / (2n)
    assert np.allclose(ds["x"], (2 * np.arange(1, 7) - 1) * 0.3048 / 12)
    for name, var in ds.variables.items():
        # CF: a flag variable has flag_values and flag_meanings instead of units
        expected = (
            {"long_name", "flag_values", "flag_meanings"}
            if name == "status"
            else {"units", "long_name"}
        )
        assert expected <= set(var.attrs), name
    assert int(ds["status"]) == 0 and np.isnan(float(ds["failure_crank_angle"]))
    assert ds["deflection"].attrs["units"] == "m" and ds["bending_stress"].attrs["units"] == "Pa"
    # even n: the midpoint is the mean of the two middle masses
    assert np.allclose(
        ds["midpoint_deflection"], ds["deflection"].sel(station=[3, 4]).mean("station")
    )
    # sigma = M (h/2)/I, I = b h^3/12
    I = 0.0254 * 0.00206**3 / 12
    assert np.allclose(ds["bending_stress"], ds["bending_moment"] * 0.00103 / I)
    # starts from rest (2.84, 2.85)
    assert np.all(ds["deflection"].isel(crank_angle=0) == 0.0)


def test_defaults_are_the_thesis_example():
    ds = flexmech.simulate(cycles=0.25)
    assert (
        float(ds["omega2"]) == 50.0
        and float(ds["mass_ratio"]) == 0.25
        and float(ds["length_ratio"]) == 0.5
    )
    assert float(ds["section_height"]) == 0.00206 and float(ds["coupler_length"]) == 0.3048


def test_dt_is_rounded_down_to_whole_samples():
    ds = flexmech.simulate(cycles=0.5, dt=2e-4)
    T = 2 * math.pi / 50
    steps = int(ds["steps_per_cycle"])
    assert steps % 360 == 0 and T / steps <= 2e-4 and T / (steps - 360) > 2e-4


BAD_SETTINGS = [
    (dict(cycles=0.0), "cycles = 0.0 is not allowed"),
    (dict(cycles=-1.0), "must be > 0"),
    (dict(cycles=math.nan), "finite number"),
    (
        dict(integrator="euler"),
        "integrator = 'euler' is not allowed: choose one of rk4, generalized-alpha",
    ),
    (dict(model="quadratic"), "model = 'quadratic' is not allowed"),
    (dict(steps_per_cycle=0), "steps_per_cycle = 0 is not allowed"),
    (dict(steps_per_cycle=100.5), "whole number"),
    (dict(steps_per_cycle=720, dt=1e-4), "give one of them"),
    (dict(dt=-1e-4), "dt = -0.0001 is not allowed"),
    (dict(rho_inf=1.5), "rho_inf = 1.5 is not allowed"),
    (dict(samples_per_cycle=0), "samples_per_cycle = 0"),
    (dict(cycles=1.001), "whole number of samples"),
]


@pytest.mark.parametrize("kwargs, message", BAD_SETTINGS)
def test_bad_settings_are_rejected(kwargs, message):
    with pytest.raises(ParameterError, match=message.replace("(", r"\(").replace(")", r"\)")):
        Settings(**kwargs)


def test_unknown_keyword_is_rejected():
    with pytest.raises(ParameterError, match="unknown keyword 'width'"):
        flexmech.simulate(width=0.02)


def test_cli_writes_the_dataset(tmp_path):
    out = tmp_path / "case.nc"
    cmd = [
        FLEXMECH,
        "simulate",
        "--omega2",
        "50",
        "--mass-ratio",
        "0.25",
        "--length-ratio",
        "0.5",
        "--n-masses",
        "9",
        "--cycles",
        "2",
        "--integrator",
        "rk4",
        "--output",
        str(out),
    ]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    ds = read_dataset(out)
    direct = flexmech.simulate(n_masses=9)
    assert np.array_equal(ds["midpoint_deflection"].values, direct["midpoint_deflection"].values)
    assert "peak |midpoint deflection|" in proc.stdout


@pytest.mark.parametrize(
    "args, message",
    [
        (["--length-ratio", "1.2"], "length_ratio = 1.2 is not allowed"),
        (["--n-masses", "-1"], "n_masses = -1 is not allowed"),
        (["--E", "-1"], "E = -1.0 is not allowed"),
        (["--cycles", "0"], "cycles = 0.0 is not allowed"),
        (["--steps-per-cycle", "360"], "stability limit"),
        (["--output", "/nonexistent/dir/x.nc"], "folder /nonexistent/dir does not exist"),
    ],
)
def test_cli_errors_are_one_line_with_status_2(tmp_path, capsys, args, message):
    status = main(["simulate", "--output", str(tmp_path / "x.nc"), *args])
    err = capsys.readouterr().err
    assert status == 2
    assert message in err and err.count("\n") == 1 and "Traceback" not in err
    assert not (tmp_path / "x.nc").exists()


def test_cli_help_gives_units_and_defaults():
    proc = subprocess.run([FLEXMECH, "simulate", "--help"], capture_output=True, text=True)
    for text in (
        "[rad/s] (default 50)",
        "[m] (default 0.3048)",
        "[Pa] (default 6.9e+10)",
        "--integrator",
    ):
        assert text in proc.stdout
    assert "simulate" in subprocess.run([FLEXMECH, "--help"], capture_output=True, text=True).stdout


def test_files_are_written_whole_and_read_with_clear_errors(tmp_path):
    from flexmech.io.storage import write_dataset

    path = write_dataset(flexmech.simulate(cycles=0.25), tmp_path / "a.nc")
    assert [p.name for p in tmp_path.iterdir()] == ["a.nc"]  # no temporary left
    (tmp_path / "junk.nc").write_bytes(b"not netcdf")
    with pytest.raises(DatasetError, match="junk.nc: not a readable NetCDF file"):
        read_dataset(tmp_path / "junk.nc")
    xr.Dataset({"a": ("t", [1.0])}).to_netcdf(tmp_path / "foreign.nc")
    with pytest.raises(DatasetError, match="foreign.nc: not a flexmech dataset"):
        read_dataset(tmp_path / "foreign.nc")
    assert read_dataset(path).attrs["Conventions"] == "CF-1.11, ACDD-1.3"
