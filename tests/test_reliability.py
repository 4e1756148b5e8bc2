"""Bad input, numerical failure, interruption and concurrency never pass silently."""

import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml

import flexmech
from flexmech import DatasetError, FlexmechWarning, ParameterError
from flexmech.cli import main
from flexmech.io.storage import read_dataset
from flexmech.studies import grid as study

from .test_workflow import REPO, SNAKEMAKE, reduced_config

PYTHON = sys.executable

# field: (API keywords, CLI arguments, config change, message), one row per bad input.
BAD = {
    "non-numeric": (dict(E="stiff"), ["--E", "stiff"], ("mechanism", {"E": "stiff"}), "E"),
    "NaN": (dict(h=math.nan), ["--h", "nan"], ("mechanism", {"h": math.nan}), "h"),
    "infinite": (dict(L3=math.inf), ["--L3", "inf"], ("mechanism", {"L3": math.inf}), "L3"),
    "zero length": (dict(L3=0.0), ["--L3", "0"], ("mechanism", {"L3": 0.0}), "L3"),
    "negative section": (dict(b=-0.01), ["--b", "-0.01"], ("mechanism", {"b": -0.01}), "b"),
    "negative modulus": (dict(E=-1.0), ["--E", "-1"], ("mechanism", {"E": -1.0}), "E"),
    "L2/L3 >= 1": (
        dict(length_ratio=1.0),
        ["--length-ratio", "1"],
        ("grid", {"length_ratio": [1.0]}),
        "length_ratio",
    ),
    "L2/L3 <= 0": (
        dict(length_ratio=0.0),
        ["--length-ratio", "0"],
        ("grid", {"length_ratio": [0.0]}),
        "length_ratio",
    ),
    "n < 0": (dict(n_masses=-1), ["--n-masses", "-1"], ("grid", {"n_masses": [-1]}), "n_masses"),
    "fractional n": (
        dict(n_masses=2.5),
        ["--n-masses", "2.5"],
        ("grid", {"n_masses": [2.5]}),
        "n_masses",
    ),
    "cycles <= 0": (
        dict(cycles=0.0),
        ["--cycles", "0"],
        ("integration", {"cycles": 0.0}),
        "cycles",
    ),
    "RK4 step too large": (
        dict(steps_per_cycle=360),
        ["--steps-per-cycle", "360"],
        ("integration", {"steps_per_cycle": 90}),
        "stability limit",
    ),
    "implicit step too large": (
        dict(integrator="generalized-alpha", steps_per_cycle=20, samples_per_cycle=4),
        [
            "--integrator",
            "generalized-alpha",
            "--steps-per-cycle",
            "20",
            "--samples-per-cycle",
            "4",
        ],
        (
            "integration",
            {"integrator": "generalized-alpha", "steps_per_cycle": 20, "samples_per_cycle": 4},
        ),
        "steps per revolution",
    ),
    "unknown integrator": (
        dict(integrator="euler"),
        ["--integrator", "euler"],
        ("integration", {"integrator": "euler"}),
        "euler",
    ),
    "unknown key": (dict(width=0.02), ["--width", "0.02"], ("mechanism", {"width": 0.02}), "width"),
}


@pytest.mark.parametrize("case", BAD, ids=list(BAD))
def test_python_api_rejects_bad_input(case):
    kwargs, _, _, message = BAD[case]
    with pytest.raises(ParameterError, match=message):
        flexmech.simulate(cycles=kwargs.pop("cycles", 0.25), **kwargs)


@pytest.mark.parametrize("case", BAD, ids=list(BAD))
def test_command_line_rejects_bad_input_in_one_line(case, tmp_path, capsys):
    _, args, _, message = BAD[case]
    out = tmp_path / "x.nc"
    try:
        status = main(["simulate", "--output", str(out), *args])
    except SystemExit as exc:  # argparse: unknown options and choices
        status = exc.code
    err = capsys.readouterr().err.strip().splitlines()
    assert status == 2
    assert len(err) == 1 and err[0].startswith("flexmech: error: ")
    assert message.split()[0].replace("_", "-") in err[0].replace("_", "-")
    assert not out.exists()


@pytest.mark.parametrize("case", BAD, ids=list(BAD))
def test_config_rejects_bad_input_naming_the_key(case, tmp_path):
    _, _, (section, changes), message = BAD[case]
    key = next(iter(changes)) if len(changes) == 1 else "steps"
    config = reduced_config()
    config[section].update(changes)
    (tmp_path / "c.yaml").write_text(yaml.safe_dump(config))
    proc = subprocess.run(
        [
            str(Path(PYTHON).with_name("flexmech")),
            "grid",
            "--config",
            str(tmp_path / "c.yaml"),
            "-o",
            str(tmp_path / "g.nc"),
        ],
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("flexmech: error: config") and key in lines[0]
    assert not (tmp_path / "g.nc").exists()


def test_unwritable_output_and_foreign_inputs(tmp_path, capsys):
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o500)
    if os.access(ro, os.W_OK):  # root may write anywhere: use a missing folder instead
        target = tmp_path / "missing" / "x.nc"
    else:
        target = ro / "x.nc"
    assert main(["simulate", "--output", str(target)]) == 2
    assert "cannot write" in capsys.readouterr().err
    (tmp_path / "foreign.nc").write_bytes(b"CDF\x01 truncated")
    assert main(["info", str(tmp_path / "foreign.nc")]) == 2
    assert "foreign.nc: not a readable NetCDF file" in capsys.readouterr().err
    xr.Dataset({"a": ("t", [1.0])}).to_netcdf(tmp_path / "other.nc")
    assert main(["info", str(tmp_path / "other.nc")]) == 2
    assert "other.nc: not a flexmech dataset" in capsys.readouterr().err


@pytest.mark.parametrize(
    "kwargs, message",
    [
        (dict(h=0.04), "coupler too thick for Euler-Bernoulli theory: h/L3 = 0.131 > 0.1"),
        (
            dict(omega2=200.0),
            "crank speed near or above the first natural frequency: omega2/omega1 = 0.634 > 0.5",
        ),
        (dict(E=1e10), "peak deflection breaks the small-deflection assumption"),
    ],
)
def test_doubtful_input_warns_and_is_recorded(kwargs, message):
    # h/L3 = 0.04/0.3048; omega2/omega1 = 200/315.3; E = 1e10 gives ~2.9 cm of deflection.
    with pytest.warns(FlexmechWarning, match=message.replace("(", r"\(").replace(")", r"\)")):
        ds = flexmech.simulate(cycles=0.5, **kwargs)
    assert message in ds.attrs["warnings"]


def failing_grid(tmp_path):
    config = reduced_config()
    config["grid"] = dict(
        omega2=[50.0, 900.0], mass_ratio=[0.25], length_ratio=[0.4, 0.5], n_masses=[5]
    )
    config.update(cases_per_job=3, figures=["fig3_05"])
    path = tmp_path / "c.yaml"
    path.write_text(yaml.safe_dump(config))
    return config, path


def test_a_failed_case_is_marked_and_the_rest_goes_on(tmp_path):
    # omega2 = 900 rad/s is 2.9 omega1: the deflection grows past L3 within half a turn.
    _, path = failing_grid(tmp_path)
    proc = subprocess.run(
        [
            str(Path(PYTHON).with_name("flexmech")),
            "grid",
            "--config",
            str(path),
            "-o",
            str(tmp_path / "g.nc"),
        ],
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 1
    assert f"2 case(s) failed, listed in {tmp_path / 'g_failed_cases.csv'}" in proc.stderr
    ds = read_dataset(tmp_path / "g.nc")
    status = ds["status"].sel(n_masses=5, mass_ratio=0.25)
    assert (status.sel(omega2=50.0) == 0).all() and (status.sel(omega2=900.0) == 3).all()
    assert np.isfinite(ds["deflection"].sel(omega2=50.0, n_masses=5)).all()
    assert np.isnan(ds["deflection"].sel(omega2=900.0, n_masses=5)).all()
    angle = ds["failure_crank_angle"].sel(omega2=900.0, n_masses=5, mass_ratio=0.25)
    assert ((angle > 0) & (angle < 360)).all()
    rows = (tmp_path / "g_failed_cases.csv").read_text().splitlines()
    assert rows[0].startswith("omega2,mass_ratio,length_ratio,n_masses,reason") and len(rows) == 3


def test_a_failed_case_is_named_not_drawn(tmp_path):
    from flexmech.plots import chapter3 as figures

    config, _ = failing_grid(tmp_path)
    ds = study.run(config)
    fig = figures.plot_histories(ds, figures.CHAPTER3["fig3_05"], 5)
    labels = fig.axes[0].get_legend_handles_labels()[1]
    assert any("900 rad/s: failed at" in label for label in labels)
    drawn = [line for line in fig.axes[0].lines if len(line.get_xdata())]
    assert len(drawn) == 2  # the zero line and the 50 rad/s curve only


def test_the_workflow_fails_after_listing_failed_cases(tmp_path):
    _, path = failing_grid(tmp_path)
    proc = subprocess.run(
        [
            SNAKEMAKE,
            "-s",
            str(REPO / "Snakefile"),
            "--directory",
            str(tmp_path),
            "--configfile",
            str(path),
            "--cores",
            "2",
        ],
        capture_output=True,
        text=True,
    )
    assert proc.returncode != 0
    assert (
        "flexmech: 2 case(s) failed, listed in results/datasets/chapter3_failed_cases.csv"
        in proc.stderr
    )
    assert (tmp_path / "results" / "datasets" / "chapter3.nc").exists()
    assert (tmp_path / "results" / "figures" / "fig3_05.png").exists()


WRITER = """
import sys, numpy as np, xarray as xr
from flexmech.io.storage import write_dataset
rng = np.random.default_rng(0)
data = {"a": (("x", "y"), rng.normal(size=(4000, 4000)))}
ds = xr.Dataset(data, attrs={"flexmech_version": "test"})
write_dataset(ds, sys.argv[1])
"""


def test_sigkill_while_writing_leaves_no_file_that_looks_complete(tmp_path):
    target = tmp_path / "big.nc"
    proc = subprocess.Popen([PYTHON, "-c", WRITER, str(target)])
    deadline = time.time() + 60
    while not list(tmp_path.glob(".big.nc.*.part")) and time.time() < deadline:
        time.sleep(0.005)
    time.sleep(0.3)  # well inside the ~2 s of compressing 128 MB
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    assert not target.exists()  # nothing under the real name
    with pytest.raises(DatasetError, match="no such file"):
        read_dataset(target)
    # The rerun completes, removes the leftover and writes the same as a clean run.
    assert subprocess.run([PYTHON, "-c", WRITER, str(target)]).returncode == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["big.nc"]
    subprocess.run([PYTHON, "-c", WRITER, str(tmp_path / "clean.nc")], check=True)
    assert xr.open_dataset(target).identical(xr.open_dataset(tmp_path / "clean.nc"))


def test_killed_workflow_reruns_to_the_clean_result_from_a_cold_numba_cache(tmp_path):
    config = reduced_config()
    config.update(cases_per_job=2, figures=["fig3_01"])
    path = tmp_path / "c.yaml"
    path.write_text(yaml.safe_dump(config))
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "numba"), "NUMBA_DEBUG_CACHE": "1"}
    cmd = [
        SNAKEMAKE,
        "-s",
        str(REPO / "Snakefile"),
        "--directory",
        str(tmp_path),
        "--configfile",
        str(path),
        "--cores",
        "2",
    ]
    proc = subprocess.Popen(
        cmd, env=env, start_new_session=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL
    )
    cases = tmp_path / "results" / "cases"
    deadline = time.time() + 120
    while (
        not (cases.is_dir() and len(list(cases.glob("chunk_*.nc"))) >= 2) and time.time() < deadline
    ):
        time.sleep(0.01)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    assert not (tmp_path / "results" / "datasets" / "chapter3.nc").exists()
    subprocess.run([*cmd, "--unlock"], env=env, check=True, capture_output=True)
    rerun = subprocess.run([*cmd, "--rerun-incomplete"], env=env, capture_output=True, text=True)
    assert rerun.returncode == 0, rerun.stderr[-3000:]
    assert not [p for p in (tmp_path / "results").rglob("*") if ".part" in p.name]
    got = read_dataset(tmp_path / "results" / "datasets" / "chapter3.nc")
    clean = study.run(config)
    assert got.drop_attrs().identical(clean.drop_attrs())
    # The cache was warmed once before the fan-out: no chunk job compiled anything.
    for log in (tmp_path / "results" / "logs").glob("simulate_chunk_*.log"):
        assert "data saved" not in log.read_text()
    # The warm-up compiled every integrator and right-hand side once: a constant passed from
    # one kernel to another (a literal 0 for a table row) would have compiled the callee a
    # second time, for its Literal[int] type, and saved a second overload (.2.nbc).
    assert compiled_once(tmp_path / "numba") == []


#: The integrators and the right-hand sides, by their cache files' names.
KERNELS = (
    "rk4.rk4",
    "rk4.rk4_blocks",
    "generalized_alpha.generalized_alpha",
    "eom.response",
    "eom.histories",
    "coupler.coupler_response",
    "foreshortening.response",
    "elastic.response",
)


def compiled_once(cache: Path) -> list[str]:
    """The kernels of ``KERNELS`` that the cache folder holds other than one overload of."""
    saved = [f.name.split("-")[0] for f in cache.rglob("*.nbc")]
    return [name for name in KERNELS if saved.count(name) != 1]


def test_two_processes_compile_from_a_cold_cache_at_once(tmp_path):
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "numba"), "NUMBA_DEBUG_CACHE": "1"}
    code = (
        "import flexmech, sys; "
        "print(float(abs(flexmech.simulate(cycles=0.5)['midpoint_deflection']).max()))"
    )
    procs = [
        subprocess.Popen([PYTHON, "-c", code], env=env, stdout=subprocess.PIPE, text=True)
        for _ in range(2)
    ]
    outs = [p.communicate(timeout=300)[0] for p in procs]
    assert all(p.returncode == 0 for p in procs)
    peaks = [line for out in outs for line in out.splitlines() if not line.startswith("[cache]")]
    assert len(set(peaks)) == 1
    third = subprocess.run(
        [PYTHON, "-c", code], env=env, capture_output=True, text=True, check=True
    )
    assert "data saved" not in third.stdout and "data loaded" in third.stdout


def _peak_in_worker():
    import flexmech

    return float(abs(flexmech.simulate(cycles=0.5)["midpoint_deflection"]).max())


def test_a_dask_local_cluster_of_two_processes_from_a_cold_cache(tmp_path, monkeypatch):
    from dask.distributed import Client, LocalCluster

    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path / "numba"))
    with LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster:
        with Client(cluster) as client:
            workers = list(client.scheduler_info()["workers"])
            futures = [client.submit(_peak_in_worker, pure=False, workers=[w]) for w in workers]
            peaks = client.gather(futures)
    assert len(peaks) == 2 and peaks[0] == peaks[1]
    # Both compiled at once into one cache; a later process loads it and compiles nothing.
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "numba"), "NUMBA_DEBUG_CACHE": "1"}
    code = "import flexmech; flexmech.simulate(cycles=0.5)"
    later = subprocess.run(
        [PYTHON, "-c", code], env=env, capture_output=True, text=True, check=True
    )
    assert "data saved" not in later.stdout and "data loaded" in later.stdout
