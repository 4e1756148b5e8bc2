"""The Snakemake workflow for real: a reduced grid into temporary folders, run twice."""

import filecmp
import hashlib
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml

REPO = Path(__file__).resolve().parents[1]
SNAKEMAKE = str(Path(sys.executable).with_name("snakemake"))
FIGS = ["fig3_01", "fig3_02", "fig3_03", "fig3_05", "fig3_11"]

pytestmark = pytest.mark.slow


def reduced_config():
    """The reduced test configuration, ``.test/config/config.yaml`` (a fresh dict each call)."""
    return yaml.safe_load((REPO / ".test" / "config" / "config.yaml").read_text())


def snakemake(workdir, *args, check=True):
    cmd = [
        SNAKEMAKE,
        "-s",
        str(REPO / "Snakefile"),
        "--directory",
        str(workdir),
        "--cores",
        "2",
        *args,
    ]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=900)
    if check and proc.returncode != 0:
        raise AssertionError(f"snakemake failed ({proc.returncode}):\n{proc.stderr[-4000:]}")
    return proc


def run_workflow(workdir: Path, config: dict):
    workdir.mkdir()
    (workdir / "config.yaml").write_text(yaml.safe_dump(config))
    snakemake(workdir, "--configfile", str(workdir / "config.yaml"))
    return workdir / "results"


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    config = reduced_config()
    base = tmp_path_factory.mktemp("workflow")
    return config, run_workflow(base / "first", config), run_workflow(base / "second", config)


def test_dataset_has_the_grid_dimensions_and_the_contract(runs):
    config, results, _ = runs
    ds = xr.open_dataset(results / "datasets" / "chapter3.nc")
    assert dict(ds["deflection"].sizes) == dict(
        omega2=3, mass_ratio=2, length_ratio=2, n_masses=2, crank_angle=181, station=6
    )
    assert ds["midpoint_deflection"].dims == (
        "omega2",
        "mass_ratio",
        "length_ratio",
        "n_masses",
        "crank_angle",
    )
    assert list(ds["crank_angle"].values[[0, -1]]) == [0.0, 720.0]
    for name in [
        "crank_angle",
        "time",
        "station",
        "x",
        "deflection",
        "midpoint_deflection",
        "bending_moment",
        "bending_stress",
    ]:
        assert {"units", "long_name"} <= set(ds[name].attrs), name
    # x_i = (2i - 1) L3/(2n): for n = 5, x_3 = L3/2 and there is no sixth station.
    assert float(ds["x"].sel(n_masses=5, station=3)) == pytest.approx(0.3048 / 2)
    assert np.isnan(float(ds["x"].sel(n_masses=5, station=6)))
    assert ds.attrs["Conventions"] == "CF-1.11, ACDD-1.3"
    assert yaml.safe_load(ds.attrs["flexmech_config"])["grid"] == config["grid"]
    for key in (
        "flexmech_version",
        "flexmech_git_commit",
        "numpy_version",
        "numba_version",
        "xarray_version",
    ):
        assert ds.attrs[key]
    # The odd-n midpoint is the middle mass; even n: the mean of the two middle masses.
    d = ds["deflection"].sel(omega2=50.0, mass_ratio=0.25, length_ratio=0.5)
    m = ds["midpoint_deflection"].sel(omega2=50.0, mass_ratio=0.25, length_ratio=0.5)
    assert np.array_equal(m.sel(n_masses=5), d.sel(n_masses=5, station=3))
    assert np.allclose(
        m.sel(n_masses=6), d.sel(n_masses=6, station=[3, 4]).mean("station"), rtol=1e-15, atol=0
    )


def test_dataset_equals_a_direct_simulation(runs):
    import flexmech

    config, results, _ = runs
    ds = xr.open_dataset(results / "datasets" / "chapter3.nc")
    one = flexmech.simulate(
        omega2=60.0, mass_ratio=0.5, length_ratio=0.4, n_masses=6, samples_per_cycle=90
    )
    got = (
        ds["deflection"]
        .sel(omega2=60.0, mass_ratio=0.5, length_ratio=0.4, n_masses=6)
        .dropna("station")
    )
    assert np.array_equal(got.values, one["deflection"].values)


def test_datasets_pass_the_cf_checker(runs):
    _, results, _ = runs
    for path in [results / "datasets" / "chapter3.nc", next((results / "cases").glob("*.nc"))]:
        proc = subprocess.run(
            [
                str(Path(sys.executable).with_name("compliance-checker")),
                "--test=cf:1.11",
                "--criteria=normal",
                str(path),
            ],
            capture_output=True,
            text=True,
        )
        assert proc.returncode == 0, proc.stdout[-3000:]
        assert "All tests passed!" in proc.stdout


def test_every_dataset_has_what_acdd_asks(runs):
    from .test_archive import check_acdd

    _, results, _ = runs
    paths = sorted(results.rglob("*.nc"))
    # The grid and its 5 parts (24 cases, 5 a job), the sweep's summary, histories and 4
    # parts (16 cases, 5 a job), 2 stability charts, the validation report and its 2 parts
    # (convergence, Galerkin at one speed), the FE comparison and its part (one speed), the
    # steady state: 20; and the four-bar's: its sweep's summary and one part (6 cases, 6 a
    # job), its chart and the study's histories: 24; the elastic rocker's sweep (its
    # summary, one part) and chart: 27.
    assert len(paths) == 6 + 6 + 2 + 3 + 2 + 1 + 4 + 3, paths
    scores = {p.relative_to(results).as_posix(): check_acdd(p) for p in paths}
    # Before the ACDD attributes chapter3.nc scored 35 of 107; now all but the standard
    # names and what cannot apply (tests/test_archive.py, check_acdd). The slider's offset
    # (the variable slider_offset, since the offset slider-crank) adds two checks, of which
    # it passes one: 48 of 92, from 47 of 90; the crank's driving torque (crank_torque)
    # adds three, of which it passes two: 50 of 95.
    assert scores["datasets/chapter3.nc"] == (50, 95)


def test_the_manifest_lists_every_file_written_and_sha256sum_accepts_it(runs):
    _, results, _ = runs
    text = (results / "MANIFEST.sha256").read_text()
    listed = dict(reversed(line.split("  ", 1)) for line in text.splitlines())
    written = {
        p.relative_to(results).as_posix()
        for p in results.rglob("*")
        if p.is_file() and p.parts[len(results.parts)] != "logs"
    } - {"MANIFEST.sha256", "report.html"}
    assert set(listed) == written
    assert {"datasets/chapter3.nc", "figures/fig3_01.pdf", "config.yaml"} <= written
    for name, digest in listed.items():
        assert hashlib.sha256((results / name).read_bytes()).hexdigest() == digest, name
    proc = subprocess.run(
        ["sha256sum", "--check", "--strict", "MANIFEST.sha256"],
        cwd=results,
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert proc.stdout.count(": OK\n") == len(written)


def test_info_prints_the_config_of_the_run(runs, capsys):
    from flexmech.cli import main

    _, results, _ = runs
    capsys.readouterr()
    assert main(["info", str(results / "datasets" / "chapter3.nc")]) == 0
    out = capsys.readouterr().out
    block = out[out.index("  config (flexmech_config):\n") :].split("\n", 1)[1]
    # The config the dataset records is the one the run wrote to results/config.yaml.
    assert yaml.safe_load(block) == yaml.safe_load((results / "config.yaml").read_text())


def test_sweep_summary_histories_and_design_map(runs):
    from flexmech.studies import sweep

    _, results, _ = runs
    summary = xr.open_dataset(results / "sweeps" / "design" / "summary.nc")
    assert summary.sizes["case"] == 16 and int((summary["status"] != 0).sum()) == 0
    assert np.array_equal(summary["case"].values, np.arange(16))
    g = sweep.grid(summary)
    assert dict(g["peak_midpoint_deflection"].sizes) == dict(
        omega2=4, mass_ratio=2, length_ratio=2, n_masses=1
    )
    hist = xr.open_dataset(results / "sweeps" / "design" / "histories.nc")
    assert hist.sizes["case"] == 1 and float(hist["omega2"]) == 40.0
    # Each file's title says what it holds (the histories once carried the summary's).
    summary = xr.open_dataset(results / "sweeps" / "design" / "summary.nc")
    assert "summary measures" in summary.attrs["title"]
    assert "histories" in hist.attrs["title"] and "summary" not in hist.attrs["title"]
    for ext in ("png", "pdf"):
        assert (results / "figures" / f"design_map_design.{ext}").stat().st_size > 1000
        assert (results / "figures" / f"stability_speed.{ext}").stat().st_size > 1000
    chart = xr.open_dataset(results / "stability" / "speed.nc")
    # Slow crank stable; omega2 = omega1 unstable (compression beyond the Euler load).
    assert (chart["largest_floquet_modulus"].sel(speed_ratio=0.1) <= 1 + 1e-4).all()
    assert (chart["largest_floquet_modulus"].sel(speed_ratio=1.0) > 1.1).all()


def test_validation_report(runs):
    _, results, _ = runs
    ds = xr.open_dataset(results / "datasets" / "validation.nc")
    assert float(ds["step_order_rk4"]) == pytest.approx(4.0, abs=0.2)
    assert float(ds["step_order_generalized_alpha"]) == pytest.approx(2.0, abs=0.2)
    assert float(ds["frequency_order"].isel(n_pair=-1, mode=0)) == pytest.approx(2.0, abs=0.1)
    assert float(ds["galerkin_lumped_difference"].max()) < 1e-3
    assert (results / "validation" / "summary.csv").read_text().startswith("check,value,expected")
    assert (results / "figures" / "validation.png").stat().st_size > 1000


def test_fe_comparison(runs):
    # The reduced validation grid is the thesis example alone. Its numbers, measured
    # independently of the workflow (tests/test_fe.py, tests/test_fidelity.py): the thesis
    # model's limit 2.94 % RMS of the FE peak over the second revolution, the foreshortening
    # model's within the 0.2 % of issue 11.
    _, results, _ = runs
    ds = xr.open_dataset(results / "datasets" / "fe_comparison.nc")
    at = dict(omega2=50.0, mass_ratio=0.25, length_ratio=0.5)
    assert float(ds["thesis_fe_rms"].sel(at)) == pytest.approx(2.94e-2, abs=1e-3)
    assert float(ds["foreshortening_fe_rms"].sel(at)) <= 2e-3
    rows = (results / "validation" / "fe_comparison.csv").read_text().splitlines()
    assert rows[0].startswith("omega2,mass_ratio,length_ratio,thesis_fe_rms_percent")
    assert len(rows) == 2 and rows[1].startswith("50,0.25,0.5,2.9")
    assert (results / "figures" / "fe_comparison.png").stat().st_size > 1000


def test_four_bar_study_outputs(runs):
    _, results, _ = runs
    ds = xr.open_dataset(results / "datasets" / "four_bar.nc")
    # .test/config: speeds 40 and 60 rad/s, n = 5, two revolutions at one sample a degree
    # (as every sweep's histories: integration.samples_per_cycle is the grid's).
    assert dict(ds["midpoint_deflection"].sizes) == dict(case=2, crank_angle=721)
    assert list(ds["omega2"].values) == [40.0, 60.0] and ds.attrs["linkage"] == "four-bar"
    assert int((ds["status"] != 0).sum()) == 0
    summary = xr.open_dataset(results / "sweeps" / "four_bar" / "summary.nc")
    assert summary.sizes["case"] == 6 and int((summary["status"] != 0).sum()) == 0
    chart = xr.open_dataset(results / "stability" / "four_bar.nc")
    assert (chart["largest_floquet_modulus"].sel(speed_ratio=0.1) <= 1 + 1e-4).all()
    # The elastic rocker's sweep (n4 = 3) and chart: the rocker's measures, its own mass.
    elastic = xr.open_dataset(results / "sweeps" / "four_bar_elastic" / "summary.nc")
    assert int((elastic["status"] != 0).sum()) == 0
    assert (elastic["peak_rocker_midpoint_deflection"] > 0).all()
    chart = xr.open_dataset(results / "stability" / "four_bar_elastic.nc")
    assert chart.attrs["rocker_n_masses"] == 3
    assert chart["mass_ratio"].values.tolist() == pytest.approx([0.9])  # L4/L3, one section
    names = ("four_bar_mechanism", "four_bar_midpoint", "design_map_four_bar")
    for name in (*names, "design_map_four_bar_elastic", "stability_four_bar_elastic"):
        for ext in ("png", "pdf"):
            assert (results / "figures" / f"{name}.{ext}").stat().st_size > 1000


def test_steady_state_outputs(runs):
    _, results, _ = runs
    ds = xr.open_dataset(results / "datasets" / "steady_state.nc")
    hist = ds["steady_midpoint_deflection"]
    assert dict(hist.sizes) == dict(omega2=3, mass_ratio=2, length_ratio=2, crank_angle=361)
    # periodic: the end of the revolution is its start
    assert np.allclose(
        hist.isel(crank_angle=0), hist.isel(crank_angle=-1), atol=1e-9 * float(abs(hist).max())
    )
    assert (results / "figures" / "steady_state.png").stat().st_size > 1000


def test_every_figure_is_written_as_png_and_pdf(runs):
    _, results, _ = runs
    for fig in FIGS:
        for ext, magic in (("png", b"\x89PNG"), ("pdf", b"%PDF")):
            path = results / "figures" / f"{fig}.{ext}"
            assert path.read_bytes()[:4] == magic
    assert not list((results / "figures").glob(".*"))  # no temporary files left


def test_two_runs_from_clean_are_identical(runs):
    _, first, second = runs
    a = xr.open_dataset(first / "datasets" / "chapter3.nc")
    b = xr.open_dataset(second / "datasets" / "chapter3.nc")
    assert a.identical(b)
    assert a.attrs == b.attrs
    for fig in [*FIGS, "design_map_design"]:
        for ext in ("png", "pdf"):
            assert filecmp.cmp(
                first / "figures" / f"{fig}.{ext}",
                second / "figures" / f"{fig}.{ext}",
                shallow=False,
            )
    sa = xr.open_dataset(first / "sweeps" / "design" / "summary.nc")
    sb = xr.open_dataset(second / "sweeps" / "design" / "summary.nc")
    assert sa.identical(sb)
    # Every file the workflow writes, byte for byte (their SHA-256, results/MANIFEST.sha256).
    assert (first / "MANIFEST.sha256").read_bytes() == (second / "MANIFEST.sha256").read_bytes()


def test_report_is_built(runs):
    _, results, _ = runs
    workdir = results.parent
    snakemake(
        workdir,
        "--configfile",
        str(workdir / "config.yaml"),
        "--report",
        str(results / "report.html"),
    )
    html = (results / "report.html").read_text()
    assert (
        "Figure 3.5. Effect of the operation speed on elastic behavior for mass ratio 0.25" in html
    )


@pytest.mark.parametrize(
    "change, message",
    [
        (lambda c: c["grid"].update(speed=[1.0]), "speed"),
        (lambda c: c["mechanism"].update(L3=-1.0), "L3"),
        (lambda c: c["integration"].update(integrator="euler"), "euler"),
        (lambda c: c.update(figure_n_masses=99), "figure_n_masses"),
        (lambda c: c["four_bar"].update(rocker_ratio=2.0), "four_bar: the four-bar with"),
    ],
)
def test_a_bad_config_stops_before_anything_runs(tmp_path, change, message):
    config = reduced_config()
    change(config)
    (tmp_path / "config.yaml").write_text(yaml.safe_dump(config))
    proc = snakemake(tmp_path, "--configfile", str(tmp_path / "config.yaml"), check=False)
    assert proc.returncode != 0
    assert message in proc.stderr
    assert not (tmp_path / "results").exists()


def test_lint_is_clean(tmp_path):
    shutil.copytree(
        REPO,
        tmp_path / "repo",
        ignore=shutil.ignore_patterns(".venv", "results", ".snakemake", ".git"),
    )
    proc = subprocess.run(
        [SNAKEMAKE, "--lint"], cwd=tmp_path / "repo", capture_output=True, text=True
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "Congratulations, your workflow is in a good condition!" in proc.stdout + proc.stderr


#: Content digests (``tests/digests.py``) of the reduced workflow's datasets as written by
#: commit a33811c, the last before the layered redesign: every number, name, unit and
#: label must stay bit for bit the same. Provenance attributes are left out of the digest.
BEFORE_REDESIGN = {
    "datasets/chapter3.nc": "486d5464018cfd4a",
    "datasets/steady_state.nc": "76a47ba49ebf6800",
    "datasets/validation.nc": "086b0d708dc484ed",
    "stability/speed.nc": "9ba9c9bae7f3bddb",
    "stability/axial_load.nc": "74f9d5e7af030156",
    "sweeps/design/summary.nc": "439d88830883f4bf",
}


@pytest.mark.parametrize("path", list(BEFORE_REDESIGN))
def test_datasets_are_bit_identical_to_those_before_the_redesign(runs, path):
    from .digests import dataset_digest

    _, results, _ = runs
    assert dataset_digest(results / path) == BEFORE_REDESIGN[path]
