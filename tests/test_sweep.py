"""Sweeps: axes, the lockstep batch against single cases, failures, the dask path, CLI."""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import flexmech
from flexmech import ParameterError
from flexmech.cli import main, parse_range
from flexmech.io.storage import read_dataset, write_dataset
from flexmech.solve import batch
from flexmech.studies import distributed, sweep

FLEXMECH = str(Path(sys.executable).with_name("flexmech"))


def test_axes_lists_linspaces_logspaces_as_rounded_decimals():
    assert list(sweep.axis("omega2", {"linspace": [30, 70, 5]})) == [30.0, 40.0, 50.0, 60.0, 70.0]
    assert list(sweep.axis("h", {"logspace": [0.001, 0.1, 3]})) == [0.001, 0.01, 0.1]
    assert list(sweep.axis("mass_ratio", [0.1, 0.25])) == [0.1, 0.25]
    # 0.1 + 0.2 is 0.30000000000000004 in binary; the axis keeps the decimal 0.3.
    assert str(sweep.axis("length_ratio", {"linspace": [0.1, 0.3, 3]})[-1]) == "0.3"
    with pytest.raises(ParameterError, match="length_ratio = 1.2 is not allowed"):
        sweep.Sweep("bad", axes={"length_ratio": [0.5, 1.2]})
    with pytest.raises(ParameterError, match="sweep axis 'speed' is not allowed"):
        sweep.Sweep("bad", axes={"speed": [1.0]})


def small():
    return sweep.Sweep(
        "small",
        axes={
            "omega2": [30.0, 50.0, 70.0],
            "length_ratio": [0.3, 0.5],
            "mass_ratio": [0.1, 0.5],
            "n_masses": [5, 8],
        },
        cases_per_job=7,
    )


@pytest.fixture(scope="module")
def summary():
    sw = small()
    return sw, sweep.run_summary(sw, 0, sw.n_cases)


def test_summary_equals_the_single_case_run_step_by_step(summary):
    sw, ds = summary
    for i in (0, 13, sw.n_cases - 1):
        c = ds.isel(case=i)
        steps = int(c["steps_per_cycle"])
        one = flexmech.simulate(
            omega2=float(c["omega2"]),
            length_ratio=float(c["length_ratio"]),
            mass_ratio=float(c["mass_ratio"]),
            n_masses=int(c["n_masses"]),
            steps_per_cycle=steps,
            samples_per_cycle=steps,
        )
        # Same arithmetic for each case whether it steps alone or in a block: equal to rounding.
        mid = one["midpoint_deflection"].values
        assert float(c["peak_midpoint_deflection"]) == pytest.approx(np.abs(mid).max(), rel=1e-12)
        assert float(c["rms_midpoint_deflection"]) == pytest.approx(
            np.sqrt(np.mean(mid[-steps - 1 : -1] ** 2)), rel=1e-9
        )
        stress = np.abs(one["bending_stress"])
        assert float(c["peak_bending_stress"]) == pytest.approx(float(stress.max()), rel=1e-12)
        where = int(np.argmax(stress.max("crank_angle").values))
        assert float(c["peak_bending_stress_x"]) == pytest.approx(float(one["x"][where]))
        fa = np.hypot(one["joint_force_A_axial"], one["joint_force_A_transverse"]).max()
        fb = np.hypot(one["joint_force_B_axial"], one["joint_force_B_transverse"]).max()
        assert float(c["peak_joint_force_A"]) == pytest.approx(float(fa), rel=1e-12)
        assert float(c["peak_joint_force_B"]) == pytest.approx(float(fb), rel=1e-12)
        assert float(c["speed_ratio"]) == pytest.approx(float(c["omega2"]) / 315.3052, rel=1e-6)


def test_lockstep_blocks_equal_one_case_blocks(summary, monkeypatch):
    sw, ds = summary
    monkeypatch.setattr(batch, "BLOCK", 1)
    alone = sweep.run_summary(sw, 0, sw.n_cases)
    # A case's step depends on the case alone, and the arithmetic of each case is the same
    # in a block of 64 as alone: the results are identical, bit for bit.
    assert alone.drop_attrs().identical(ds.drop_attrs())


def test_chunks_cover_the_product_once():
    sw = small()
    cases = np.concatenate([sweep.chunk_summary(sw, k)["case"].values for k in range(sw.n_chunks)])
    assert sw.n_chunks == 4 and np.array_equal(cases, np.arange(sw.n_cases))


def test_a_failed_case_is_marked_and_the_rest_goes_on(tmp_path):
    sw = sweep.Sweep("f", axes={"omega2": [50.0, 900.0], "n_masses": [5]})
    ds = sweep.run_summary(sw, 0, 2)
    assert list(ds["status"].values) == [0, 3]
    assert np.isnan(float(ds["peak_midpoint_deflection"][1])) and np.isfinite(
        float(ds["peak_midpoint_deflection"][0])
    )
    assert 0 < float(ds["failure_crank_angle"][1]) < 360
    assert sweep.write_failures(ds, tmp_path / "f.csv") == 1


def test_dask_local_cluster_gives_the_in_process_result(tmp_path):
    sw = small()
    got = distributed.run(sw, tmp_path / "s.nc", workers=2, progress=False)
    ref = sweep.run_summary(sw, 0, sw.n_cases)
    for name in ("peak_midpoint_deflection", "peak_bending_stress", "status"):
        assert np.array_equal(got[name].values, ref[name].values)
    assert read_dataset(tmp_path / "s.nc").sizes["case"] == sw.n_cases


def test_collect_merges_parts_lazily(tmp_path):
    sw = small()
    paths = []
    for k in range(sw.n_chunks):
        paths.append(tmp_path / f"chunk_{k:04d}.nc")
        write_dataset(sweep.chunk_summary(sw, k), paths[-1])
    sweep.write_collected(paths, tmp_path / "all.nc")
    ds = read_dataset(tmp_path / "all.nc")
    g = sweep.grid(ds)
    assert dict(g["peak_midpoint_deflection"].sizes) == dict(
        omega2=3, mass_ratio=2, length_ratio=2, n_masses=2
    )


def test_command_line_ranges():
    assert parse_range("omega2", "30:70:40") == {"linspace": [30.0, 70.0, 40]}
    assert parse_range("mass_ratio", "0.1,0.25,0.5") == [0.1, 0.25, 0.5]
    assert parse_range("n_masses", "9") == [9.0]
    with pytest.raises(
        ParameterError, match="omega2 = '30:70' is not allowed: give start:stop:count"
    ):
        parse_range("omega2", "30:70")


def test_command_line_sweep_ad_hoc(tmp_path):
    out = tmp_path / "sweep.nc"
    proc = subprocess.run(
        [
            FLEXMECH,
            "sweep",
            "--omega2",
            "30:70:5",
            "--length-ratio",
            "0.2:0.6:3",
            "--mass-ratio",
            "0.1,0.25",
            "--n-masses",
            "9",
            "--cycles",
            "2",
            "--workers",
            "2",
            "--output",
            str(out),
        ],
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 0, proc.stderr
    assert "30/30 cases" in proc.stderr and "cases/s" in proc.stderr  # the progress line
    ds = read_dataset(out)
    assert ds.sizes["case"] == 30 and int((ds["status"] != 0).sum()) == 0


def test_command_line_sweep_errors(tmp_path, capsys):
    assert main(["sweep", "--omega2", "30:70", "-o", str(tmp_path / "x.nc")]) == 2
    assert "omega2 = '30:70' is not allowed" in capsys.readouterr().err
    assert main(["sweep", "-o", str(tmp_path / "x.nc")]) == 2
    assert "no sweep given" in capsys.readouterr().err
    assert (
        main(
            [
                "sweep",
                "--config",
                "config/config.yaml",
                "--name",
                "nope",
                "-o",
                str(tmp_path / "x.nc"),
            ]
        )
        == 2
    )
    assert "sweep 'nope' is not in the config" in capsys.readouterr().err
