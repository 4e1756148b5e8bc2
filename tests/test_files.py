"""Files: outputs never destroy what is not theirs, fail in one line, are checked when read
and are the same bytes when made again from the same inputs.

Root-safe: CI runs as root, whom permissions do not stop, so nothing here relies on
EACCES: devices are stood in for by named pipes made in the test's folder, read-only
files are judged by their mode bits, and a full disk is a file size limit
(RLIMIT_FSIZE, which binds root too) or an injected ENOSPC.
"""

import errno
import os
import re
import stat
import subprocess
import sys
import time

import netCDF4
import numpy as np
import pytest
import xarray as xr
import yaml

import flexmech
from flexmech import DatasetError
from flexmech.cli import main
from flexmech.io import storage
from flexmech.io.storage import check_output, read_dataset, write_dataset, write_text
from flexmech.studies import chunks, sweep

from .digests import dataset_digest
from .test_workflow import reduced_config

PYTHON = sys.executable
CASE = ["--cycles", "0.1", "--n-masses", "3"]  # a case of a fraction of a second


def one_line(capsys) -> str:
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err, err
    return err


def listing(folder) -> list[str]:
    return sorted(p.name for p in folder.iterdir())


def dead_pid() -> int:
    proc = subprocess.run(
        [sys.executable, "-c", "import os; print(os.getpid())"],
        text=True,
        capture_output=True,
        check=True,
    )
    return int(proc.stdout)


def part_name(target: str, pid: int) -> str:
    """A temporary name as atomic_write gives it, of writer ``pid`` on this host."""
    return f".{target}.{storage._HOST}.{pid}.{'0' * 16}.part"


def tiny_config(tmp_path, name="c.yaml"):
    config = reduced_config()
    config["grid"] = dict(omega2=[50.0], mass_ratio=[0.25], length_ratio=[0.5], n_masses=[5])
    config["integration"]["cycles"] = 0.1
    path = tmp_path / name
    path.write_text(yaml.safe_dump(config))
    return path


# Finding 1: files that are not ours are never destroyed.


@pytest.mark.parametrize("kind", ["named pipe", "symbolic link"])
def test_an_output_that_is_not_a_regular_file_is_left_alone(tmp_path, capsys, kind):
    target = tmp_path / "out.nc"
    if kind == "named pipe":  # stands in for /dev/null, /dev/full: not a regular file
        os.mkfifo(target)
    else:
        (tmp_path / "kept.txt").write_text("kept")
        target.symlink_to(tmp_path / "kept.txt")
    assert main(["simulate", *CASE, "-o", str(target)]) == 2
    assert f"it is a {kind}; an output is a regular file or absent" in one_line(capsys)
    st = os.lstat(target)
    assert stat.S_ISFIFO(st.st_mode) if kind == "named pipe" else stat.S_ISLNK(st.st_mode)
    assert [p for p in listing(tmp_path) if p.endswith(".part")] == []
    for device in ("/dev/null", "/dev/full"):  # checked by their mode: nothing is opened
        with pytest.raises(DatasetError, match="it is a character device"):
            check_output(device)


def test_an_input_of_the_run_is_never_its_output(tmp_path, capsys):
    config = tiny_config(tmp_path)
    before = config.read_bytes()
    assert main(["grid", "--config", str(config), "-o", str(config)]) == 2
    assert f"it is an input of this run ({config})" in one_line(capsys)
    assert main(["sweep", "--config", str(config), "--name", "design", "-o", str(config)]) == 2
    assert "it is an input of this run" in one_line(capsys)
    # The grid's second output, its list of failed cases, is checked likewise.
    named = tiny_config(tmp_path, "g_failed_cases.csv")
    kept = named.read_bytes()
    assert main(["grid", "--config", str(named), "-o", str(tmp_path / "g.nc")]) == 2
    assert "g_failed_cases.csv: it is an input of this run" in one_line(capsys)
    assert config.read_bytes() == before and named.read_bytes() == kept
    assert not (tmp_path / "g.nc").exists()
    # A collect never writes over one of its parts.
    with pytest.raises(DatasetError, match="it is an input of this run"):
        sweep.write_collected([config], config)


def test_a_read_only_output_is_kept_and_a_replaced_one_keeps_its_mode(tmp_path, capsys):
    target = tmp_path / "ro.nc"
    target.write_text("mine")
    target.chmod(0o444)
    assert main(["simulate", *CASE, "-o", str(target)]) == 2
    assert "it is read-only (mode 0444)" in one_line(capsys)
    assert target.read_text() == "mine" and stat.S_IMODE(target.stat().st_mode) == 0o444
    private = tmp_path / "private.csv"
    private.write_text("old")
    private.chmod(0o600)
    write_text(private, "new")
    assert private.read_text() == "new" and stat.S_IMODE(private.stat().st_mode) == 0o600


@pytest.mark.parametrize("name", ["*.nc", "x[1].nc", "?.nc"])
def test_the_cleanup_removes_only_the_leftovers_of_its_own_path(tmp_path, name):
    dead = dead_pid()
    others = [
        part_name("a.nc", dead),  # a killed writer of another output: its own run cleans it
        part_name("x1.nc", dead),
        ".a.nc.k2x9q1zz.part",  # the names of earlier versions (mkstemp)
        ".x1.nc.k2x9q1zz.part",
    ]
    for other in others:
        (tmp_path / other).write_text("someone else's")
    mine_dead = part_name(name, dead)  # a writer of this path that was killed
    mine_live = part_name(name, os.getppid())  # one that writes it now
    (tmp_path / mine_dead).write_text("stale")
    (tmp_path / mine_live).write_text("in progress")
    write_text(tmp_path / name, "done")
    assert listing(tmp_path) == sorted([*others, mine_live, name])


WRITER = """
import sys, time
from pathlib import Path
from flexmech.io.storage import atomic_write

def write(tmp):
    Path(tmp).write_text("first")
    Path(sys.argv[2]).touch()  # tell the test: my temporary file exists
    while not Path(sys.argv[3]).exists():  # wait until the other writer has finished
        time.sleep(0.01)

atomic_write(sys.argv[1], write)
"""


def test_two_writers_of_one_path_both_finish_with_one_complete_file(tmp_path):
    target, started, go = tmp_path / "same.nc", tmp_path / "started", tmp_path / "go"
    first = subprocess.Popen(
        [PYTHON, "-c", WRITER, str(target), str(started), str(go)], stderr=subprocess.PIPE
    )
    try:
        deadline = time.monotonic() + 60
        while not started.exists() and first.poll() is None and time.monotonic() < deadline:
            time.sleep(0.01)
        assert started.exists(), first.stderr.read().decode()
        write_text(target, "second")  # meanwhile: it must leave the first one's file alone
        assert target.read_text() == "second"
    finally:
        go.touch()
        err = first.communicate(timeout=60)[1].decode()
    assert first.returncode == 0, err  # no FileNotFoundError: its temporary file was kept
    assert target.read_text() == "first"  # the last to finish stays, complete
    assert listing(tmp_path) == ["go", "same.nc", "started"]


# Finding 5 (files): one line, not a traceback.


@pytest.mark.parametrize("output", ["DIR", "", ".", "sub/", "DIR/."])
def test_an_output_that_names_a_folder_fails_in_one_line(tmp_path, capsys, monkeypatch, output):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "DIR").mkdir()
    assert main(["simulate", *CASE, "-o", output]) == 2
    err = one_line(capsys)
    assert "is not allowed: give a file name" in err if output == "" else "folder" in err
    assert listing(tmp_path) == ["DIR"] and listing(tmp_path / "DIR") == []


def test_info_of_a_folder_or_a_pipe_says_what_it_is(tmp_path, capsys):
    os.mkfifo(tmp_path / "pipe.nc")
    assert main(["info", str(tmp_path)]) == 2
    assert f"{tmp_path}: is a folder, not a dataset" in one_line(capsys)
    assert main(["info", str(tmp_path / "pipe.nc")]) == 2  # and does not hang opening it
    assert "pipe.nc: is a named pipe, not a dataset" in one_line(capsys)
    assert main(["info", str(tmp_path / "none.nc")]) == 2
    assert "none.nc: no such file" in one_line(capsys)


FULL = """
import resource, signal, sys
import numpy as np, xarray as xr
from flexmech import DatasetError
from flexmech.io.storage import write_dataset
from flexmech.studies.chunks import write_failures

signal.signal(signal.SIGXFSZ, signal.SIG_IGN)  # a write past the limit fails, EFBIG
resource.setrlimit(resource.RLIMIT_FSIZE, (50_000, resource.RLIM_INFINITY))
n = 5000
ds = xr.Dataset(
    {"midpoint_deflection": ("case", np.random.default_rng(0).normal(size=n)),
     "status": ("case", np.full(n, 3, np.int8)),
     "failure_crank_angle": ("case", np.full(n, 10.0))},
    coords={"case": np.arange(n), "omega2": ("case", np.linspace(1, 2, n))},
)
for write in (lambda: write_dataset(ds, sys.argv[1] + "/d.nc"),
              lambda: write_failures(ds, ["case", "omega2"], sys.argv[1] + "/f.csv")):
    try:
        write()
    except DatasetError as exc:
        print(exc)
"""


def test_a_full_disk_fails_in_one_line_and_leaves_no_temporary(tmp_path, capsys, monkeypatch):
    # The real failures of the NetCDF library and of a text write, under a size limit.
    proc = subprocess.run([PYTHON, "-c", FULL, str(tmp_path)], capture_output=True, text=True)
    assert proc.returncode == 0 and "Traceback" not in proc.stderr, proc.stderr
    lines = proc.stdout.splitlines()
    assert len(lines) == 2, proc.stdout
    assert lines[0].startswith(f"cannot write {tmp_path}/d.nc: the NetCDF library failed")
    assert lines[1] == f"cannot write {tmp_path}/f.csv: File too large"
    assert listing(tmp_path) == []

    # Through the command line: ENOSPC from the writer, one line, status 2, nothing left.
    def full(*args, **kwargs):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(xr.Dataset, "to_netcdf", full)
    assert main(["simulate", *CASE, "-o", str(tmp_path / "x.nc")]) == 2
    assert f"cannot write {tmp_path / 'x.nc'}: No space left on device" in one_line(capsys)
    assert listing(tmp_path) == []


# Finding 9: corruption is refused, in one line.


def flip_lowest_bit(path, values: np.ndarray) -> None:
    """Flip the lowest mantissa bit of the middle value of ``values``, stored raw in ``path``."""
    raw = bytearray(path.read_bytes())
    at = raw.find(np.ascontiguousarray(values, "<f8").tobytes())
    assert at > 0, "the coordinate is not stored as raw values"
    raw[at + 8 * (len(values) // 2)] ^= 1
    path.write_bytes(bytes(raw))


@pytest.fixture(scope="module")
def case():
    return flexmech.simulate(cycles=0.25, n_masses=3)


def test_every_variable_and_coordinate_carries_a_checksum(tmp_path, case):
    path = write_dataset(case, tmp_path / "a.nc")
    with netCDF4.Dataset(path) as nc:
        unchecked = [
            v.name for v in nc.variables.values() if v.ndim and not v.filters()["fletcher32"]
        ]
    assert unchecked == []
    # The checksum is encoding only: the content digest (variables, values, attributes,
    # read undecoded) is that of the same dataset written without it.
    encoding = storage.encoding_for(case)
    for e in encoding.values():
        e.pop("fletcher32", None)
    case.to_netcdf(tmp_path / "b.nc", engine="netcdf4", encoding=encoding)
    assert dataset_digest(path) == dataset_digest(tmp_path / "b.nc")


@pytest.mark.parametrize("name", ["crank_angle", "time"])
def test_a_bit_flip_in_a_coordinate_is_refused(tmp_path, capsys, case, name):
    path = write_dataset(case, tmp_path / "a.nc")
    flip_lowest_bit(path, case[name].values)
    with pytest.raises(DatasetError, match="a.nc: .*damaged"):
        read_dataset(path)
    assert main(["info", str(path)]) == 2
    assert "damaged" in one_line(capsys)


def doctored(ds, tmp_path, change) -> str:
    ds = change(ds.copy(deep=True))
    path = tmp_path / "doctored.nc"
    ds.to_netcdf(path, engine="netcdf4")  # past write_dataset, which would refuse some
    return str(path)


def _millimetres(ds):
    ds["midpoint_deflection"] = ds["midpoint_deflection"] * 1000
    ds["midpoint_deflection"].attrs = {"units": "mm", "long_name": "scaled by hand"}
    return ds


def _far_angle(ds):
    angle = ds["crank_angle"].values.copy()
    angle[-1] = 6.5e6
    return ds.assign_coords(crank_angle=("crank_angle", angle, ds["crank_angle"].attrs))


def _fast_crank(ds):
    return ds.assign_coords(omega2=((), 2 * float(ds["omega2"]), ds["omega2"].attrs))


def _attribute(**attrs):
    def change(ds):
        ds.attrs.update(attrs)
        return ds

    return change


def _variable(name, value):
    def change(ds):
        ds[name] = value
        return ds

    return change


@pytest.mark.parametrize(
    "change, message",
    [
        (_millimetres, "variable 'midpoint_deflection' has units 'mm': flexmech writes it in 'm'"),
        (_far_angle, "crank_angle = 6.5e+06 degree is not allowed: crank angles in [0, 90]"),
        (_fast_crank, "time differs from crank_angle / omega2 is not allowed"),
        (_attribute(cycles=-1.0), "the cycles attribute = -1.0 is not allowed"),
        (_variable("status", np.int8(9)), "status = 9 is not allowed"),
        (_variable("extra", 1.0), "variable 'extra' is not allowed"),
        (
            lambda ds: ds.assign(bending_stress=ds["bending_stress"] * np.nan),  # a lost chunk
            "variable 'bending_stress' with no value for any case that ran ok is not allowed",
        ),
    ],
)
def test_units_and_impossible_coordinates_are_refused(tmp_path, capsys, case, change, message):
    path = doctored(case, tmp_path, change)
    with pytest.raises(DatasetError, match=re.escape(message)):
        read_dataset(path)
    assert main(["info", path]) == 2
    assert message in one_line(capsys)


def test_a_dataset_in_other_units_is_not_written(tmp_path, case):
    ds = case.copy(deep=True)
    ds["midpoint_deflection"].attrs["units"] = "mm"
    with pytest.raises(DatasetError, match="variable 'midpoint_deflection' is in 'mm'"):
        write_dataset(ds, tmp_path / "mm.nc")
    assert listing(tmp_path) == []


# Finding 10: the same inputs give the same bytes.


def test_two_collects_of_the_same_parts_are_the_same_bytes(tmp_path):
    sw = sweep.Sweep(
        "s", axes={"omega2": [30.0, 50.0, 70.0], "n_masses": [3, 5]}, cycles=0.1, cases_per_job=2
    )
    parts = [
        write_dataset(sweep.chunk_summary(sw, k), tmp_path / f"part_{k}.nc", case_dims=("case",))
        for k in range(sw.n_chunks)
    ]
    first = sweep.write_collected(parts, tmp_path / "a.nc").read_bytes()
    second = sweep.write_collected(parts, tmp_path / "b.nc").read_bytes()
    assert first == second
    # Streamed or loaded, the content is the same.
    loaded = chunks.collect(parts).load()
    write_dataset(loaded, tmp_path / "loaded.nc")
    assert dataset_digest(tmp_path / "a.nc") == dataset_digest(tmp_path / "loaded.nc")


def test_a_sweep_rerun_without_failures_leaves_no_stale_list(tmp_path, capsys, monkeypatch):
    from flexmech.studies import distributed

    def run(sw, out, scheduler=None, workers=None):  # the sweep, without a cluster
        ds = sweep.run_summary(sw, 0, sw.n_cases)
        write_dataset(ds, out)
        return ds

    monkeypatch.setattr(distributed, "run", run)
    stale = tmp_path / "s_failed_cases.csv"
    stale.write_text("case,omega2,reason,failure_crank_angle_deg\n0,30,diverged,12\n")
    args = ["sweep", "--omega2", "30,40", "--n-masses", "3", "--cycles", "0.1"]
    assert main([*args, "-o", str(tmp_path / "s.nc")]) == 0
    assert stale.read_text().splitlines() == ["case,omega2,n_masses,reason,failure_crank_angle_deg"]
