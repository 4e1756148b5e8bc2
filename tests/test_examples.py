"""The worked examples of examples/ run, write what their README says, and print the truth.

Every examples/*.py runs as a subprocess in its quick mode (FLEXMECH_EXAMPLES_QUICK=1),
writing into a temporary folder (FLEXMECH_EXAMPLES_OUT). A new example needs an entry in
OUTPUTS, or its test fails saying so; one number per example is checked against its files
or a second, independent computation.
"""

import os
import re
import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"

#: The files each example writes.
OUTPUTS = {
    "one_case": ["one_case.nc", "one_case.png"],
    "custom_sweep": ["custom_sweep.nc", "custom_sweep.png"],
    "stability_chart": ["stability_chart.nc", "stability_chart.png"],
    "read_archive": [
        "archive_omega2_40.nc",
        "archive_omega2_50.nc",
        "archive_omega2_60.nc",
        "read_archive.png",
    ],
}


def number(pattern: str, text: str) -> float:
    match = re.search(pattern, text)
    assert match, f"no line matching {pattern!r} in the output:\n{text}"
    return float(match.group(1))


def check_one_case(out: Path, stdout: str) -> None:
    ds = xr.load_dataset(out / "one_case.nc")
    assert int(ds["n_masses"]) == 9
    peak = number(r"peak \|midpoint deflection\| = ([\d.]+) mm", stdout)
    assert peak == pytest.approx(1e3 * float(abs(ds["midpoint_deflection"]).max()), abs=2e-6)
    stress = number(r"peak \|bending stress\| = ([\d.]+) MPa", stdout)
    assert stress == pytest.approx(1e-6 * float(abs(ds["bending_stress"]).max()), abs=2e-6)


def check_custom_sweep(out: Path, stdout: str) -> None:
    import flexmech

    ds = xr.load_dataset(out / "custom_sweep.nc")
    assert ds.sizes["case"] == 5 * 3 * 2 * 1  # omega2 x length_ratio x mass_ratio x n_masses
    assert int((ds["status"] != 0).sum()) == 0
    worst = ds.isel(case=int(ds["peak_midpoint_deflection"].argmax("case")))
    peak = number(r"largest peak \|midpoint deflection\|: ([\d.]+) mm", stdout)
    assert peak == pytest.approx(1e3 * float(worst["peak_midpoint_deflection"]), abs=2e-6)
    # The same case simulated alone (another driver, its own step, the peak over stored
    # samples, not steps): 4e-4 apart. It is a large deflection (6.7 % of L3): warned about.
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", flexmech.FlexmechWarning)
        alone = flexmech.simulate(
            omega2=float(worst.omega2),
            mass_ratio=float(worst.mass_ratio),
            length_ratio=float(worst.length_ratio),
            n_masses=5,
            cycles=2.0,
        )
    assert float(abs(alone["midpoint_deflection"]).max()) == pytest.approx(
        float(worst["peak_midpoint_deflection"]), rel=1e-3
    )


def check_stability_chart(out: Path, stdout: str) -> None:
    ds = xr.load_dataset(out / "stability_chart.nc")
    modulus = ds["largest_floquet_modulus"]
    assert modulus.sizes["speed_ratio"] == 4
    tol = ds.attrs["stability_tolerance"]
    for lam in ds["length_ratio"].values:
        count = int((modulus.sel(length_ratio=lam) > 1 + tol).sum())
        assert number(rf"L2/L3 = {lam:g}: (\d+) of 4 unstable", stdout) == count
    # The slow-crank limit is stable (tests/test_stability.py checks it in depth).
    assert float(modulus.isel(speed_ratio=0).max()) <= 1 + tol


def check_read_archive(out: Path, stdout: str) -> None:
    parts = [xr.load_dataset(out / name) for name in OUTPUTS["read_archive"][:3]]
    combined = xr.concat(parts, dim="omega2", coords="different", compat="equals", join="exact")
    np.testing.assert_array_equal(combined["omega2"].values, [40.0, 50.0, 60.0])
    at_90 = number(r"\n\s*50(?:\.0)?\s+(-?[\d.]+)", stdout)  # the table's row omega2 = 50
    assert at_90 == pytest.approx(1e3 * float(parts[1].midpoint_deflection.sel(crank_angle=90)))


CHECKS = {
    "one_case": check_one_case,
    "custom_sweep": check_custom_sweep,
    "stability_chart": check_stability_chart,
    "read_archive": check_read_archive,
}


@pytest.mark.parametrize("script", sorted(EXAMPLES.glob("*.py")), ids=lambda p: p.stem)
def test_example(script: Path, tmp_path: Path) -> None:
    name = script.stem
    assert name in OUTPUTS and name in CHECKS, (
        f"examples/{script.name} has no entry in OUTPUTS and CHECKS of tests/test_examples.py: "
        "add the files it writes and one number to check"
    )
    out = tmp_path / "out"
    env = {
        **os.environ,
        "FLEXMECH_EXAMPLES_QUICK": "1",
        "FLEXMECH_EXAMPLES_OUT": str(out),
        "MPLBACKEND": "Agg",
    }
    done = subprocess.run(
        [sys.executable, str(script)], env=env, capture_output=True, text=True, timeout=300
    )
    assert done.returncode == 0, f"{script.name} failed:\n{done.stdout}\n{done.stderr}"
    for file in OUTPUTS[name]:
        path = out / file
        assert path.is_file() and path.stat().st_size > 0, f"{script.name} did not write {file}"
        if file.endswith(".png"):
            assert path.read_bytes()[:8] == PNG_SIGNATURE, f"{file} is not a PNG file"
        elif file.endswith(".nc"):
            with xr.open_dataset(path) as ds:
                assert ds.attrs["flexmech_version"]
    CHECKS[name](out, done.stdout)
