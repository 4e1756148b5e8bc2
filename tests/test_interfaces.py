"""Every interface answers bad input in one line: the command line, the Python API, the
config and the workflow; one rule for numbers everywhere; a user's config replaces the
default; and a fuzz of every subcommand's arguments."""

import copy
import os
import re
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from flexmech import Mechanism, ParameterError, Settings
from flexmech import cli as cli_module
from flexmech.cli import main, parse_range
from flexmech.io.storage import write_dataset
from flexmech.studies import chunks, distributed, sweep
from flexmech.studies.config import validate_config
from flexmech.studies.grid import n_chunks
from flexmech.studies.sweep import Sweep

from .test_workflow import REPO, SNAKEMAKE, reduced_config

FLEXMECH = str(Path(sys.executable).with_name("flexmech"))
#: Arguments that keep a case tiny: 3 masses, a twentieth of a revolution.
TINY = ["--n-masses", "3", "--cycles", "0.05"]


def run_cli(argv, capsys):
    """(status, stdout, stderr lines) of ``flexmech argv`` in this process."""
    capsys.readouterr()
    try:
        status = main([str(a) for a in argv])
    except SystemExit as exc:  # argparse: usage errors (2), --help and --version (0)
        status = exc.code
    out, err = capsys.readouterr()
    return status, out, err.strip().splitlines()


def assert_one_error_line(status, err, *words, code=2):
    assert status == code, (status, err)
    assert len(err) == 1 and err[0].startswith("flexmech: "), err
    for word in words:
        assert word in err[0], (word, err)


def tiny_config():
    """The reduced config cut to one tiny case, a one-case sweep, nothing else."""
    config = reduced_config()
    config["integration"].update(cycles=0.1, samples_per_cycle=90)
    config["grid"] = dict(omega2=[50.0], mass_ratio=[0.25], length_ratio=[0.5], n_masses=[3])
    config.update(figure_n_masses=3, figures=["fig3_01", "fig3_02"], cases_per_job=1)
    config["sweeps"] = {"s": {"parameters": {"omega2": [50.0], "n_masses": [3]}}}
    config["sweeps"]["s"]["integration"] = {"cycles": 0.05}
    config["stability_charts"] = {}
    config.pop("steady_state")
    config["validation"] = {"enabled": False}
    return config


# 5. Tracebacks instead of one line ------------------------------------------------------


def test_config_files_that_cannot_be_read_are_one_line(tmp_path, capsys):
    (tmp_path / "bad.yaml").write_text("a: [1,\n")
    (tmp_path / "binary.yaml").write_bytes(b"\xff\xfe\x00\x81garbage")
    (tmp_path / "list.yaml").write_text("- 1\n- 2\n")
    for name in ("missing.yaml", "bad.yaml", "binary.yaml", "list.yaml"):
        path = tmp_path / name
        for argv in (
            ["sweep", "--config", path, "--name", "x", "-o", tmp_path / "s.nc"],
            ["grid", "--config", path, "-o", tmp_path / "g.nc"],
        ):
            status, _, err = run_cli(argv, capsys)
            assert_one_error_line(status, err, name)
    assert not list(tmp_path.glob("*.nc"))


def _closed_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_a_scheduler_that_cannot_be_reached_is_one_line_and_quick(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(distributed, "SCHEDULER_TIMEOUT", "1s")
    for address in (f"tcp://127.0.0.1:{_closed_port()}", "garbage::", "tcp://"):
        started = time.perf_counter()
        status, _, err = run_cli(
            ["sweep", "--omega2", "50", *TINY, "--scheduler", address, "-o", tmp_path / "s.nc"],
            capsys,
        )
        assert_one_error_line(status, err, "cannot reach the dask scheduler at", address)
        assert time.perf_counter() - started < 20
    assert not (tmp_path / "s.nc").exists()


def test_workers_are_checked(tmp_path, capsys):
    base = ["sweep", "--omega2", "50", *TINY, "-o", tmp_path / "s.nc"]
    status, _, err = run_cli([*base, "--workers", "2", "--scheduler", "tcp://h:1"], capsys)
    assert_one_error_line(status, err, "--workers", "--scheduler")
    status, _, err = run_cli([*base, "--workers", str(100 * (os.cpu_count() or 1))], capsys)
    assert_one_error_line(status, err, "workers")


@pytest.mark.parametrize("flag", ["--rho", "--L3", "--h"])
@pytest.mark.parametrize("command", ["simulate", "stability"])
def test_absurd_values_are_refused_before_the_eigenvalues(flag, command, tmp_path, capsys):
    # Before: numpy.linalg.LinAlgError (eigvalsh of overflowing numbers), a traceback.
    argv = [command, flag, "1e-300", "--n-masses", "3", "-o", tmp_path / "x.nc"]
    status, _, err = run_cli(argv, capsys)
    assert_one_error_line(status, err, flag.lstrip("-"))
    assert not (tmp_path / "x.nc").exists()


@pytest.mark.parametrize(
    "fields", [dict(rho=1e-300), dict(L3=1e-300), dict(h=1e-200), dict(L3=1e200)]
)
def test_absurd_mechanisms_are_refused_by_the_api(fields):
    with pytest.raises(ParameterError, match="finite number > 0") as info:
        Mechanism(**fields)
    assert "\n" not in str(info.value)


def test_a_closed_stdout_ends_info_quietly(tmp_path):
    path = tmp_path / "case.nc"
    assert main(["simulate", *TINY, "-o", str(path)]) == 0
    proc = subprocess.Popen(
        [FLEXMECH, "info", str(path)], stdout=subprocess.PIPE, stderr=subprocess.PIPE
    )
    proc.stdout.close()  # `| head -0`: the reader has gone before the first line
    err = proc.stderr.read().decode()
    assert proc.wait(timeout=60) == 141
    assert err == ""


def test_info_of_a_dataset_with_string_variables_is_one_line(tmp_path, capsys):
    import xarray as xr

    from flexmech.io.variables import VARIABLES

    for name in ("midpoint_deflection", "peak_midpoint_deflection", "status"):
        attrs = {
            k: v
            for k, v in vars(VARIABLES[name]).items()
            if k in ("units", "long_name") and v is not None
        }
        ds = xr.Dataset(
            {name: ("case", np.array(["a", "bb"], dtype=object), attrs)},
            attrs={"flexmech_version": "0"},
        )
        ds.to_netcdf(tmp_path / f"{name}.nc")
        status, _, err = run_cli(["info", tmp_path / f"{name}.nc"], capsys)
        assert_one_error_line(status, err, name)


@pytest.mark.parametrize("error", [KeyboardInterrupt, BrokenPipeError, MemoryError])
def test_interrupts_and_closed_pipes_are_one_line_in_process(error, monkeypatch, capsys):
    def raises(args):
        raise error()

    monkeypatch.setattr(cli_module, "_info", raises)
    status, _, err = run_cli(["info", "x.nc"], capsys)
    if error is KeyboardInterrupt:
        assert (status, err) == (130, ["flexmech: interrupted"])
    elif error is BrokenPipeError:
        assert (status, err) == (141, [])
    else:
        assert_one_error_line(status, err, "memory", code=1)


def test_ctrl_c_during_a_sweep_is_one_line_and_closes_the_cluster(tmp_path):
    argv = [FLEXMECH, "sweep", "--omega2", "20:100:600", "--length-ratio", "0.2:0.6:12"]
    argv += ["--n-masses", "9", "--cycles", "2", "--workers", "2", "--cases-per-job", "60"]
    proc = subprocess.Popen(
        [*argv, "-o", str(tmp_path / "s.nc")],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        start_new_session=True,  # its own process group, as a terminal's foreground job
        # A test runner may start this with SIGINT ignored: a terminal does not.
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    try:
        first = proc.stderr.read(1)  # the progress line: the cluster is up and running
        assert first, "the sweep ended before its first progress line"
        time.sleep(0.5)
        os.killpg(proc.pid, signal.SIGINT)  # Ctrl-C reaches the whole foreground group
        out, err = proc.communicate(timeout=120)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
    lines = [x for x in (first + err).decode().replace("\r", "\n").splitlines() if x.strip()]
    lines = [x for x in lines if not x.startswith("[")]  # the progress bar
    assert proc.returncode == 130, lines
    assert lines == ["flexmech: interrupted"]
    assert not (tmp_path / "s.nc").exists()


def test_dask_shutdown_messages_are_not_shown(caplog):
    import logging

    with caplog.at_level(logging.WARNING, logger="distributed"):
        with distributed._quiet_dask():
            logging.getLogger("distributed.comm").error("CommClosedError: in <TCP (closed)>")
        logging.getLogger("distributed.comm").warning("after: shown")
    assert [r.getMessage() for r in caplog.records] == ["after: shown"]


BAD_AXES = {
    "two bounds": ({"omega2": {"linspace": [1, 2]}}, "omega2"),
    "a bare count": ({"omega2": {"linspace": 5}}, "omega2"),
    "no range kind": ({"omega2": {}}, "omega2"),
    "two range kinds": ({"omega2": {"linspace": [1, 2, 3], "logspace": [1, 2, 3]}}, "omega2"),
    "unknown range kind": ({"omega2": {"arange": [1, 2, 3]}}, "arange"),
    "empty list": ({"omega2": []}, "omega2"),
    "empty array": ({"omega2": np.array([])}, "omega2"),
    "2-D array": ({"omega2": np.ones((2, 2))}, "omega2"),
    "nested list": ({"omega2": [[40, 50]]}, "omega2"),
    "text": ({"omega2": "fast"}, "omega2"),
    "None": ({"omega2": None}, "omega2"),
    "a list, not a mapping": ([40, 50], "axes"),
    "no axis": ({}, "axes"),
    "unknown axis": ({"speed": [1]}, "speed"),
    "zero count": ({"omega2": {"linspace": [1, 2, 0]}}, "count"),
    "fractional count": ({"omega2": {"linspace": [1, 2, 2.5]}}, "count"),
    "huge count": ({"omega2": {"linspace": [1, 2, 10**12]}}, "count"),
    "logspace through 0": ({"h": {"logspace": [0, 1, 3]}}, "h.logspace start"),
    "a value twice": ({"omega2": [50, 50.0]}, "50"),
    "a value twice after rounding": ({"omega2": {"linspace": [50, 50, 3]}}, "50"),
}


@pytest.mark.parametrize("case", BAD_AXES, ids=list(BAD_AXES))
def test_sweep_api_refuses_malformed_axes_in_one_line(case):
    axes, word = BAD_AXES[case]
    with pytest.raises(ParameterError) as info:
        Sweep(name="x", axes=axes)
    assert "\n" not in str(info.value) and word in str(info.value), str(info.value)


@pytest.mark.parametrize(
    "kwargs, word",
    [
        (dict(histories={"L3": [0.3]}), "L3"),  # not an axis: a KeyError in a job
        (dict(histories={"omega2": [45.0]}), "45"),  # selects no case
        (dict(histories={"omega2": [50.0, 50.0]}), "twice"),
        (dict(histories=[50.0]), "histories"),
        (dict(mechanism={"width": 0.02}), "width"),  # a TypeError before
        (dict(mechanism=Mechanism()), "mechanism"),
    ],
)
def test_sweep_api_refuses_bad_selections_and_fields_in_one_line(kwargs, word):
    with pytest.raises(ParameterError) as info:
        Sweep(name="x", axes={"omega2": [50.0, 60.0]}, **kwargs)
    assert "\n" not in str(info.value) and word in str(info.value), str(info.value)


# 6. The workflow fails late: every section is checked when the DAG is built -------------


def _drop(values, value):
    return [v for v in values if v != value]


LATE = {
    "validation speed 0": (lambda c: c["validation"]["grid"].update(omega2=[0]), "validation.grid"),
    "validation speeds twice": (
        lambda c: c["validation"]["grid"].update(omega2=[50.0, 50.0]),
        "validation.grid.omega2",
    ),
    "chart L2/L3 = 1.5": (
        lambda c: c["stability_charts"]["speed"].update(length_ratio=[1.5]),
        "stability_charts.speed",
    ),
    "chart axial load < 0": (
        lambda c: c["stability_charts"]["axial_load"].update(axial_load=[-0.1]),
        "stability_charts.axial_load",
    ),
    "chart value twice": (
        lambda c: c["stability_charts"]["speed"].update(speed_ratio=[0.1, 0.1]),
        "stability_charts.speed",
    ),
    "negative steady speeds": (
        lambda c: c["steady_state"].update(peak_speeds=[-10.0, 40.0]),
        "steady_state.peak_speeds",
    ),
    "steady speeds range through 0": (
        lambda c: c["steady_state"].update(peak_speeds={"linspace": [-10.0, 40.0, 3]}),
        "steady_state.peak_speeds",
    ),
    "histories select no case": (
        lambda c: c["sweeps"]["design"]["histories"].update(omega2=[45.0]),
        "sweeps.design",
    ),
    "histories key not an axis": (
        lambda c: c["sweeps"]["design"]["histories"].update(L3=[0.3048]),
        "sweeps.design",
    ),
    "duplicate sweep values with map": (
        lambda c: c["sweeps"]["design"]["parameters"].update(mass_ratio=[0.25, 0.25]),
        "sweeps.design",
    ),
    "map without length_ratio": (
        lambda c: (
            c["sweeps"]["design"]["parameters"].pop("length_ratio"),
            c["sweeps"]["design"]["histories"].pop("length_ratio"),
        ),
        "sweeps.design.map",
    ),
    "sweep step above the RK4 limit": (
        lambda c: c["sweeps"]["design"]["integration"].update(steps_per_cycle=8),
        "sweeps.design.integration.steps_per_cycle",
    ),
    "grid without a figure's speed": (
        lambda c: c["grid"].update(omega2=_drop(c["grid"]["omega2"], 50.0)),
        "grid.omega2",
    ),
    "grid without a figure's length ratio": (
        lambda c: c["grid"].update(length_ratio=[0.4]),
        "grid.length_ratio",
    ),
    "axis of no form": (
        lambda c: c["sweeps"]["design"]["parameters"].update(omega2={"linspace": [1, 2]}),
        "sweeps.design.parameters.omega2",
    ),
}


@pytest.mark.parametrize("case", LATE, ids=list(LATE))
def test_every_section_is_checked_before_anything_runs(case):
    change, key = LATE[case]
    config = reduced_config()
    change(config)
    with pytest.raises(ParameterError) as info:
        validate_config(config)
    message = str(info.value)
    assert "\n" not in message and message.startswith(f"config key {key}"), message


def test_figures_left_out_need_no_cases():
    config = reduced_config()
    config["grid"]["length_ratio"] = [0.4]  # none of these figures needs 0.5
    config["figures"] = ["fig3_01", "fig3_12"]  # fig3_12: L2/L3 varies, omega2 60, M4/M3 0.25
    config["grid"]["omega2"] = [60.0]
    config["validation"] = {"enabled": False}
    config["sweeps"] = {}
    validate_config(config)


def _dry_run(workdir: Path, *args):
    proc = subprocess.run(
        [SNAKEMAKE, "-s", str(REPO / "Snakefile"), "--directory", str(workdir), "-n", "--cores"]
        + ["1", *args],
        capture_output=True,
        text=True,
        timeout=300,
    )
    return proc


def test_a_dry_run_fails_in_one_line_for_a_config_wrong_from_the_start(tmp_path):
    config = reduced_config()
    config["validation"]["grid"]["omega2"] = [0]
    (tmp_path / "c.yaml").write_text(yaml.safe_dump(config))
    proc = _dry_run(tmp_path, "--configfile", str(tmp_path / "c.yaml"))
    lines = [x for x in proc.stderr.splitlines() if x.strip()]
    assert proc.returncode != 0
    assert len(lines) == 1 and lines[0].startswith("flexmech: error: config key validation.grid")


# 7. A user's config replaces the default; every study can be switched off ---------------


def test_a_users_config_replaces_the_default_and_switches_every_study_off(tmp_path):
    # The default config where the workflow looks for it, as in the repository.
    (tmp_path / "config").mkdir()
    (tmp_path / "config" / "config.yaml").write_text((REPO / "config" / "config.yaml").read_text())
    mine = reduced_config()
    mine["sweeps"] = {"design": {"parameters": {"omega2": [50.0]}, "cases_per_job": 5}}
    mine.update(stability_charts={}, figures=[], validation={"enabled": False})
    mine.pop("steady_state")
    (tmp_path / "my.yaml").write_text(yaml.safe_dump(mine))
    proc = _dry_run(tmp_path, "--configfile", str(tmp_path / "my.yaml"))
    assert proc.returncode == 0, proc.stderr[-2000:]
    text = proc.stdout + proc.stderr
    jobs = dict(re.findall(r"^(\w+)\s+(\d+)$", text, re.MULTILINE))
    # One case of omega2 = 50 alone: nothing of the default sweep's other axes (63 cases,
    # 13 jobs) is merged in; no chart, steady state, validation or figure of the default.
    assert jobs["sweep_chunk"] == "1", jobs
    for rule in jobs:
        assert not rule.startswith(("stability", "steady", "validation", "figure")), jobs
    # Without --configfile the default config is read (and every study is on).
    proc = _dry_run(tmp_path)
    assert proc.returncode == 0, proc.stderr[-2000:]
    jobs = dict(re.findall(r"^(\w+)\s+(\d+)$", proc.stdout + proc.stderr, re.MULTILINE))
    assert {"sweep_chunk", "stability_chart", "steady_state", "validation"} <= set(jobs)


def test_every_study_can_be_switched_off_in_the_config():
    config = tiny_config()
    config.update(sweeps={}, figures=[])
    validated = validate_config(copy.deepcopy(config))
    assert validated["validation"]["enabled"] is False
    assert validated["sweeps"] == {} and validated["stability_charts"] == {}
    assert "steady_state" not in validated
    assert validate_config(reduced_config())["validation"]["enabled"] is True


# 11. One rule for numbers, at every entry point -------------------------------------------

REFUSED_TEXT = ["5_0", "５０", "0x10", "1/2", " 50", "50 ", "", "inf", "-inf", "nan", "1e999"]
TAKEN_TEXT = {"50": 50.0, "5e1": 50.0, "50.": 50.0, ".5e2": 50.0, "+50": 50.0, "5E+1": 50.0}


@pytest.mark.parametrize("text", REFUSED_TEXT)
def test_numbers_of_another_form_are_refused_everywhere(text, tmp_path, capsys):
    with pytest.raises(ParameterError, match="omega2"):
        Mechanism(omega2=text)
    with pytest.raises(ParameterError, match="cycles"):
        Settings(cycles=text)
    with pytest.raises(ParameterError, match="rho_inf"):
        Settings(rho_inf=text.replace("50", "0.5"))
    with pytest.raises(ParameterError, match="omega2"):
        parse_range("omega2", text)
    for argv in (  # --flag=value: argparse would take -inf for an option
        ["simulate", f"--omega2={text}", *TINY],
        ["stability", "--n-masses", "3", f"--L3={text}"],
        ["sweep", f"--omega2={text}", *TINY],
        ["sweep", f"--omega2=40:60:{text}", *TINY],
        ["sweep", f"--omega2=40,{text}", *TINY],
    ):
        status, _, err = run_cli([*argv, "-o", tmp_path / "x.nc"], capsys)
        assert_one_error_line(status, err, "not allowed")
    assert not (tmp_path / "x.nc").exists()


@pytest.mark.parametrize("text", TAKEN_TEXT)
def test_plain_decimal_and_scientific_notation_are_taken(text):
    assert Mechanism(omega2=text).omega2 == TAKEN_TEXT[text]
    assert parse_range("omega2", text) == [TAKEN_TEXT[text]]


@pytest.mark.parametrize("whole", [9.0, "9.0", "9e0", np.float64(9.0), np.int64(9), "9"])
def test_a_whole_number_written_as_a_float_is_that_integer_everywhere(whole):
    assert Mechanism(n_masses=whole).n_masses == 9
    assert type(Mechanism(n_masses=whole).n_masses) is int
    assert Settings(samples_per_cycle=whole, cycles=1.0).samples_per_cycle == 9
    assert Sweep(name="x", axes={"omega2": [50.0]}, cases_per_job=whole).cases_per_job == 9
    assert Sweep(name="x", axes={"n_masses": [whole]}).axes["n_masses"].tolist() == [9]


def test_whole_numbers_as_floats_in_the_config_are_integers():
    config = reduced_config()
    config["cases_per_job"] = 5.0  # the schema accepts it (JSON Schema: 5.0 is an integer)
    config["figure_n_masses"] = 5.0
    config["grid"]["n_masses"] = [5.0, 6.0]
    config["integration"]["samples_per_cycle"] = 90.0
    config["sweeps"]["design"]["parameters"]["omega2"] = {"linspace": [30.0, 60.0, 4.0]}
    config["stability_charts"]["speed"]["n_masses"] = 3.0
    config["steady_state"]["n_masses"] = 9.0
    validated = validate_config(config)
    assert validated == validate_config(reduced_config())
    for value in (
        validated["cases_per_job"],
        validated["figure_n_masses"],
        *validated["grid"]["n_masses"],
        validated["sweeps"]["design"]["parameters"]["omega2"]["linspace"][2],
    ):
        assert type(value) is int
    assert n_chunks(validated) == 5  # a TypeError (slice indices) with 5.0


@pytest.mark.parametrize("fraction", [9.5, "9.5", "9.000001"])
def test_a_fractional_count_is_refused_everywhere(fraction, tmp_path, capsys):
    with pytest.raises(ParameterError, match="n_masses"):
        Mechanism(n_masses=fraction)
    config = reduced_config()
    config["cases_per_job"] = float(fraction)
    with pytest.raises(ParameterError, match="cases_per_job"):
        validate_config(config)
    status, _, err = run_cli(
        ["simulate", "--n-masses", str(fraction), "--cycles", "0.05", "-o", tmp_path / "x.nc"],
        capsys,
    )
    assert_one_error_line(status, err, "n_masses")


@pytest.mark.parametrize("text", ["50,50", "40,50,40", "50:50:3", "40:40.0:2"])
def test_a_value_given_twice_on_the_command_line_is_refused(text, tmp_path, capsys):
    status, _, err = run_cli(["sweep", "--omega2", text, *TINY, "-o", tmp_path / "x.nc"], capsys)
    assert_one_error_line(status, err, "omega2", "given")


@pytest.mark.parametrize(
    "change, key",
    [
        (lambda c: c["grid"].update(omega2=[40.0, 40.0]), "grid.omega2"),
        (lambda c: c["validation"]["grid"].update(mass_ratio=[0.25, 0.25]), "validation.grid"),
        (
            lambda c: c["sweeps"]["design"]["histories"].update(omega2=[40.0, 40.0]),
            "sweeps.design.histories.omega2",
        ),
        (
            lambda c: c["sweeps"]["design"]["parameters"].update(n_masses=[5, 5.0]),
            "sweeps.design",
        ),
        (lambda c: c["steady_state"].update(peak_speeds=[40.0, 40.0]), "steady_state"),
    ],
)
def test_a_value_given_twice_in_the_config_is_refused(change, key):
    config = reduced_config()
    change(config)
    with pytest.raises(ParameterError) as info:
        validate_config(config)
    assert str(info.value).startswith(f"config key {key}"), str(info.value)


def test_the_rule_is_stated_in_help_and_in_the_config_readme(capsys):
    for command in ("simulate", "grid", "sweep", "stability", "info"):
        status, out, _ = run_cli([command, "--help"], capsys)
        text = " ".join(out.split())
        assert status == 0
        assert "5_0" in text and "9.0" in text and "twice" in text, command
    readme = " ".join((REPO / "config" / "README.md").read_text().split())
    assert "5_0" in readme and "`9.0`" in readme and "twice" in readme


# Fuzz: random arguments to every subcommand ------------------------------------------------

#: Malformed or extreme values, tried on every option.
TRICKY = [
    *REFUSED_TEXT,
    "0",
    "-1",
    "-0",
    "1e-300",
    "1e300",
    "1e-320",
    "abc",
    "--",
    "-o",
    ",",
    ":",
    "1:2",
    "1:2:3:4",
    "True",
    "None",
    "[1]",
    "{}",
]
#: Valid values of each option, near its default: the point is malformed input, not long runs.
PLAUSIBLE = {
    "--omega2": ["40", "50", "60.0", "1e2"],
    "--mass-ratio": ["0.1", "0.25", "5e-1"],
    "--length-ratio": ["0.3", "0.5", ".4", "0.99"],
    "--L3": ["0.3048", "0.25", "3e-1"],
    "--E": ["6.9e10", "2E11", "1e9"],
    "--rho": ["2770", "7.8e3"],
    "--b": ["0.0254", "0.01"],
    "--h": ["0.00206", "2e-3", "0.001"],
    "--rayleigh-alpha": ["0", "0.5"],
    "--rayleigh-beta": ["0", "1e-6"],
    "--cycles": ["0.05", "0.1", "5e-2"],
    "--dt": ["1e-4", "2e-5"],
    "--rho-inf": ["0", "0.5", "1"],
}
COUNTS = ["1", "2", "3", "4", "9.0", "3e0", "2.5", "1e1"]
#: Text made of the characters of numbers that is not a plain number (5_0, 1e, 1..2, ...).
ODD_TEXT = st.text(alphabet="0123456789.eE+-,:_x ", max_size=6).filter(
    lambda s: not re.fullmatch(r"[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?", s)
)
COUNT = st.one_of(st.sampled_from(TRICKY), st.sampled_from(COUNTS), ODD_TEXT)


def real(flag):
    """Values of a number option: malformed, extreme, odd text or plausible."""
    return st.one_of(st.sampled_from(TRICKY), ODD_TEXT, st.sampled_from(PLAUSIBLE[flag]))


def sweep_range(flag):
    """Values of a sweep range option: a value, a list or start:stop:count."""
    good = st.sampled_from(PLAUSIBLE[flag])
    counts = st.one_of(st.sampled_from(COUNTS), st.sampled_from(TRICKY))
    return st.one_of(
        real(flag),
        st.lists(st.one_of(good, st.sampled_from(TRICKY)), min_size=1, max_size=3).map(",".join),
        st.tuples(good, good, counts).map(":".join),
    )


CASE = [f for f in PLAUSIBLE if f not in ("--cycles", "--dt", "--rho-inf")] + ["--n-masses"]
FLAGS = {
    "simulate": {
        **{flag: COUNT if flag == "--n-masses" else real(flag) for flag in CASE},
        "--cycles": real("--cycles"),
        "--integrator": st.sampled_from(["rk4", "generalized-alpha", "euler", ""]),
        "--steps-per-cycle": COUNT,
        "--dt": real("--dt"),
        "--samples-per-cycle": COUNT,
        "--model": st.sampled_from(["nonlinear", "linear", "Linear"]),
        "--rho-inf": real("--rho-inf"),
    },
    "stability": {
        **{flag: COUNT if flag == "--n-masses" else real(flag) for flag in CASE},
        "--steps-per-cycle": COUNT,
    },
    "sweep": {
        **{
            flag: sweep_range(flag)
            for flag in CASE
            if flag.startswith("--") and "rayl" not in flag and flag != "--n-masses"
        },
        "--n-masses": st.one_of(
            COUNT, st.lists(st.sampled_from(COUNTS), min_size=1, max_size=2).map(",".join)
        ),
        "--cycles": real("--cycles"),
        "--cases-per-job": COUNT,
        "--workers": COUNT,
        "--scheduler": st.sampled_from(["garbage::", "tcp://", "tcp://127.0.0.1:1"]),
        "--name": st.sampled_from(["s", "none", ""]),
        "--config": st.sampled_from(["tiny.yaml", "junk.yaml", "missing.yaml"]),
    },
    "grid": {"--config": st.sampled_from(["tiny.yaml", "junk.yaml", "missing.yaml", "bad.yaml"])},
    "info": {},
}


@st.composite
def arguments(draw):
    """A subcommand and random arguments: known flags with odd values, unknown flags, junk."""
    command = draw(st.sampled_from(sorted(FLAGS)))
    flags = FLAGS[command]
    argv = [command]
    chosen = []
    if flags:
        chosen = draw(st.lists(st.sampled_from(sorted(flags)), max_size=4, unique=True))
        for flag in chosen:
            value = draw(flags[flag])
            # Mostly --flag=value, so that a value such as -1 or -inf reaches the checks.
            argv += [f"{flag}={value}"] if draw(st.integers(0, 3)) else [flag, value]
        if command in ("simulate", "sweep"):  # keep the cases tiny unless chosen
            argv += [x for f, v in zip(TINY[::2], TINY[1::2]) if f not in chosen for x in (f, v)]
    if command == "grid" and not chosen:  # mostly with the one option it needs
        argv += ["--config", draw(flags["--config"])] if draw(st.integers(0, 3)) else []
    if command == "stability" and "--n-masses" not in argv:
        argv += ["--n-masses", "3"]
    if command == "info":
        argv.append(draw(st.sampled_from(["case.nc", "junk.nc", "missing.nc", "tiny.yaml"])))
    if not draw(st.integers(0, 5)):  # now and then a stray argument
        argv.append(draw(st.sampled_from(["--bogus", "-x", "7", "--omega2", "--output", "-h"])))
    if command != "info" and draw(st.integers(0, 4)):  # mostly with an output
        argv += ["-o", draw(st.sampled_from(["out/o.nc", "out/o", "out/missing/o.nc"]))]
    return argv


def _serial_run(sw, output, scheduler=None, workers=None, progress=True):
    """distributed.run in this process, chunk after chunk (no cluster to start per example)."""
    ds = chunks.collect([sweep.chunk_summary(sw, k) for k in range(sw.n_chunks)])
    write_dataset(ds, output)
    return ds


def _snapshot(root: Path) -> dict:
    return {
        str(p.relative_to(root)): (p.stat().st_size, p.stat().st_mtime_ns)
        for p in root.rglob("*")
        if p.is_file()
    }


@pytest.fixture(scope="module")
def fuzz_dir(tmp_path_factory):
    root = tmp_path_factory.mktemp("fuzz")
    (root / "out").mkdir()
    (root / "tiny.yaml").write_text(yaml.safe_dump(tiny_config()))
    (root / "bad.yaml").write_text("grid: [1,\n")
    (root / "junk.yaml").write_text("- just\n- a list\n")
    (root / "junk.nc").write_bytes(b"CDF\x01 not really")
    assert main(["simulate", *TINY, "-o", str(root / "case.nc")]) == 0
    return root


def _error_lines(err: str) -> list[str]:
    """The lines of stderr, without progress lines (rewritten in place) and warnings."""
    lines = []
    for line in err.split("\n"):
        for part in line.split("\r"):
            part = part.strip()
            if not part or re.match(r"flexmech: .*: \d+% done", part):
                continue
            if not part.startswith("flexmech: warning:"):
                lines.append(part)
    return lines


@settings(
    max_examples=100,
    deadline=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
)
@given(argv=arguments())
def test_fuzz_every_subcommand(argv, fuzz_dir, monkeypatch, capsys):
    monkeypatch.chdir(fuzz_dir)
    monkeypatch.setattr(distributed, "run", _serial_run)
    before = _snapshot(fuzz_dir)
    capsys.readouterr()
    try:
        status = main(argv)
    except SystemExit as exc:  # argparse: usage errors (2), --help (0)
        status = exc.code
    out, err = capsys.readouterr()
    after = _snapshot(fuzz_dir)
    assert status in (0, 1, 2), (argv, status, err)
    assert "Traceback" not in out + err, (argv, err)
    errors = _error_lines(err)
    assert len(errors) <= 1, (argv, errors)
    assert all(e.startswith("flexmech: ") for e in errors), (argv, errors)
    assert (status == 0) == (not errors), (argv, status, errors)
    changed = {k for k in before.keys() | after.keys() if before.get(k) != after.get(k)}
    assert all(k.startswith("out/") for k in changed), (argv, changed)
