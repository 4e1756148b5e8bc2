"""The ``flexmech`` command line."""

from __future__ import annotations

import argparse
import json
import os
import sys
import textwrap
import warnings
from pathlib import Path

import yaml

from ._version import __version__
from .errors import DatasetError, ParameterError, SolverError
from .io.case import simulate
from .io.provenance import LIBRARIES
from .io.storage import check_output, read_dataset, write_dataset
from .model import LINKAGE_CLASSES, FourBar
from .model.checks import NUMBER_FORM, WHOLE_FORM, positive_int, real
from .model.four_bar import BRANCHES, FOUR_BAR_FIELDS
from .model.mechanism import FIELD_DESCRIPTIONS, Mechanism
from .solve.settings import INTEGRATORS, MODELS
from .studies import grid, stability, sweep
from .studies.chunks import write_failures
from .studies.config import load_config

#: The thesis example mechanism: the defaults of the case options.
DEFAULTS = Mechanism()


class Parser(argparse.ArgumentParser):
    """argparse, with its errors in one line (no usage dump): what was wrong, where to look."""

    def error(self, message):
        """Exit with status 2 and one line: the message and a pointer to --help."""
        self.exit(2, f"flexmech: error: {message} (see {self.prog} --help)\n")


# Numbers are passed on as typed and checked by Mechanism and Settings, so that the
# command line and the Python API give the same message for the same mistake.

#: The one rule for numbers (``flexmech.model.checks``), told by every ``--help``.
NUMBERS_HELP = (
    f"Numbers: {NUMBER_FORM}, finite (not 5_0, 0x10, inf or nan); a whole number (a count "
    f"such as --n-masses) may be written with a fraction of zero ({WHOLE_FORM}); no value "
    "may be given twice in a list or range. The same rule holds for the Python API and the "
    "config files."
)


#: The command-line flag of each mechanism field (``Mechanism`` and ``FourBar``).
CASE_FLAGS = {
    "omega2": "--omega2",
    "mass_ratio": "--mass-ratio",
    "length_ratio": "--length-ratio",
    "offset_ratio": "--offset-ratio",
    "n_masses": "--n-masses",
    "L3": "--L3",
    "E": "--E",
    "rho": "--rho",
    "b": "--b",
    "h": "--h",
    "rayleigh_alpha": "--rayleigh-alpha",
    "rayleigh_beta": "--rayleigh-beta",
    "ground_ratio": "--ground-ratio",
    "rocker_ratio": "--rocker-ratio",
    "branch": "--branch",
    "rocker_inertia_ratio": "--rocker-inertia-ratio",
    "rocker_n_masses": "--rocker-masses",
    "rocker_E": "--rocker-E",
    "rocker_rho": "--rocker-rho",
    "rocker_b": "--rocker-b",
    "rocker_h": "--rocker-h",
    "coupler_inertia_ratio": "--coupler-inertia-ratio",
}


def _add_case_options(parser: argparse.ArgumentParser) -> None:
    case = parser.add_argument_group(
        "case (defaults: the thesis example mechanism; the four-bar's in flexmech.model.FourBar)"
    )
    case.add_argument(
        "--linkage",
        default="slider-crank",
        choices=sorted(LINKAGE_CLASSES),
        help="the linkage (default slider-crank); --mass-ratio is then the slider's or the "
        "rigid rocker's mass over M3",
    )
    four_bar = FourBar()
    for field, flag in CASE_FLAGS.items():
        # Not given: the linkage's own default (FourBar has a crank of its own).
        if field in FOUR_BAR_FIELDS:
            value = getattr(four_bar, field)
            if value is None:
                value = "the coupler's"
            shown = f"four-bar only; default {value if isinstance(value, str) else f'{value:.4g}'}"
        elif getattr(four_bar, field) != getattr(DEFAULTS, field):
            shown = f"default {getattr(DEFAULTS, field):g}, four-bar {getattr(four_bar, field):g}"
        else:
            shown = f"default {getattr(DEFAULTS, field):g}"
        case.add_argument(
            flag,
            dest=field,
            default=None,
            metavar="N" if field in ("n_masses", "rocker_n_masses") else "X",
            help=f"{FourBar.describe(field)} ({shown})",
        )


def _case_fields(args) -> dict:
    """The mechanism fields given on the command line (the others keep their defaults)."""
    return {f: getattr(args, f) for f in CASE_FLAGS if getattr(args, f) is not None}


def _add_integration_options(parser: argparse.ArgumentParser) -> None:
    run = parser.add_argument_group("integration")
    run.add_argument(
        "--cycles", default=2.0, help="crank revolutions from rest at theta2 = 0 (default 2)"
    )
    run.add_argument(
        "--integrator",
        choices=INTEGRATORS,
        default="rk4",
        help="rk4: explicit, step limited by the highest lumped frequency; generalized-alpha: "
        "implicit (Chung & Hulbert 1993) (default rk4)",
    )
    steps = run.add_mutually_exclusive_group()
    steps.add_argument(
        "--steps-per-cycle",
        default=None,
        metavar="N",
        help="integration steps per revolution, rounded up to a multiple of --samples-per-cycle "
        "(default: rk4 at 80%% of its stability limit, generalized-alpha 4096)",
    )
    steps.add_argument(
        "--dt", default=None, metavar="S", help="time step [s] instead of --steps-per-cycle"
    )
    run.add_argument(
        "--samples-per-cycle",
        default=360,
        metavar="N",
        help="stored samples per revolution (default 360: one per degree)",
    )
    run.add_argument(
        "--model",
        choices=MODELS,
        default="nonlinear",
        help="all terms of eq. 2.79, linearised in v, or with the chord's foreshortening "
        "(default nonlinear)",
    )
    run.add_argument(
        "--rho-inf",
        default=0.9,
        metavar="X",
        help="generalized-alpha spectral radius at infinite step, in [0, 1] (default 0.9)",
    )


def build_parser() -> argparse.ArgumentParser:
    """The parser of the ``flexmech`` command and its subcommands.

    Subcommands: ``simulate`` (one case), ``grid`` (a config's grid, in this process),
    ``sweep`` (a design-space sweep on dask), ``stability`` (Floquet multipliers of one
    case) and ``info`` (summarise a dataset and its provenance). Numbers are passed on as
    typed, to be checked by ``Mechanism`` and ``Settings``.

    Returns
    -------
    argparse.ArgumentParser
        A ``Parser``: its errors are one line, exit status 2.
    """
    parser = Parser(
        prog="flexmech",
        description="Dynamics of the slider-crank mechanism with an elastic coupler (Çömen 2011). "
        "All quantities in SI units.",
        epilog=NUMBERS_HELP,
    )
    parser.add_argument("--version", action="version", version=f"flexmech {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    sim = sub.add_parser(
        "simulate",
        epilog=NUMBERS_HELP,
        help="simulate one case from rest and write its NetCDF dataset",
        description="Simulate one case from rest at theta2 = 0 and write its dataset (NetCDF-4, "
        "names and units of docs/conventions.md).",
    )
    _add_case_options(sim)
    _add_integration_options(sim)
    sim.add_argument(
        "--output", "-o", required=True, metavar="FILE", help="NetCDF file to write, e.g. case.nc"
    )
    grid = sub.add_parser(
        "grid",
        epilog=NUMBERS_HELP,
        help="run the grid of a workflow config in this process (no Snakemake)",
        description="Run every case of the grid in a config file (the format of "
        "config/config.yaml) "
        "and write the combined dataset. Failed cases are kept, marked, and listed in FILE's "
        "_failed_cases.csv; the exit status is 1 if any failed.",
    )
    grid.add_argument(
        "--config", required=True, metavar="YAML", help="config file, e.g. config/config.yaml"
    )
    grid.add_argument("--output", "-o", required=True, metavar="FILE", help="NetCDF file to write")
    sw = sub.add_parser(
        "sweep",
        epilog=NUMBERS_HELP,
        help="run a design-space sweep on a dask.distributed cluster, summary measures per case",
        description="Run a sweep: named in a config (--config FILE --name NAME) or given here, "
        "each "
        "range as start:stop:count (a linspace), a,b,c (a list) or one value. Cases are run in "
        "chunks on a dask.distributed LocalCluster (or --scheduler ADDRESS), each chunk one "
        "numba-parallel kernel call; the summary (peak and RMS midpoint deflection, peak bending "
        "stress and where, peak joint forces, omega2/omega1, status) goes to --output.",
    )
    sw.add_argument(
        "--config", metavar="YAML", help="config file holding sweeps: (e.g. config/config.yaml)"
    )
    sw.add_argument("--name", metavar="NAME", help="sweep name in the config")
    for flag, field in (
        ("--omega2", "omega2"),
        ("--mass-ratio", "mass_ratio"),
        ("--length-ratio", "length_ratio"),
        ("--offset-ratio", "offset_ratio"),
        ("--ground-ratio", "ground_ratio"),
        ("--rocker-ratio", "rocker_ratio"),
        ("--rocker-inertia-ratio", "rocker_inertia_ratio"),
        ("--n-masses", "n_masses"),
        ("--L3", "L3"),
        ("--E", "E"),
        ("--rho", "rho"),
        ("--b", "b"),
        ("--h", "h"),
    ):
        sw.add_argument(
            flag,
            dest=field,
            metavar="RANGE",
            help=f"{FourBar.describe(field)}: start:stop:count, a,b,c or a value",
        )
    sw.add_argument(
        "--linkage",
        default="slider-crank",
        choices=sorted(LINKAGE_CLASSES),
        help="the linkage of every case (default slider-crank; the four-bar takes "
        "--ground-ratio, --rocker-ratio and --rocker-inertia-ratio)",
    )
    sw.add_argument(
        "--branch",
        default=None,
        choices=sorted(BRANCHES),
        help="the four-bar's assembly branch (default open)",
    )
    sw.add_argument(
        "--rocker-masses",
        dest="rocker_n_masses",
        default=None,
        metavar="N",
        help="the four-bar's rocker: 0 rigid (default), N >= 1 elastic with N lumped masses "
        "(the coupler's section)",
    )
    sw.add_argument("--cycles", default=2.0, help="crank revolutions from rest (default 2)")
    sw.add_argument(
        "--model",
        default=None,
        choices=MODELS,
        help="the equations of every case, as simulate's --model (default nonlinear; a "
        "config's sweep names its own)",
    )
    sw.add_argument(
        "--cases-per-job", default=4096, metavar="N", help="cases per dask task (default 4096)"
    )
    sw.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        help="address of a running dask scheduler (default: a LocalCluster)",
    )
    sw.add_argument(
        "--workers",
        default=None,
        metavar="N",
        help="LocalCluster worker processes (default: one per core)",
    )
    sw.add_argument(
        "--output",
        "-o",
        required=True,
        metavar="FILE",
        help="NetCDF file for the summary, e.g. sweep.nc",
    )
    stab = sub.add_parser(
        "stability",
        epilog=NUMBERS_HELP,
        help="Floquet multipliers of the linearised coupler over one revolution",
        description="Dynamic stability of one case: the Floquet multipliers of the equations "
        "linearised about v = 0 (monodromy over one crank revolution). Writes "
        "floquet_multiplier_real, "
        "_imag, _modulus and largest_floquet_modulus; the case is unstable where a multiplier lies "
        "outside the unit circle.",
    )
    _add_case_options(stab)
    stab.add_argument(
        "--steps-per-cycle",
        default=None,
        metavar="N",
        help="RK4 steps per revolution (default: 4x the simulate default)",
    )
    stab.add_argument(
        "--output", "-o", required=True, metavar="FILE", help="NetCDF file to write, e.g. f.nc"
    )
    info = sub.add_parser(
        "info",
        epilog=NUMBERS_HELP,
        help="summarise a flexmech dataset and what made it",
        description="Summarise a flexmech NetCDF dataset, and print its provenance: the "
        "flexmech version and git commit, date_created, the numpy, numba and xarray "
        "versions, and the config (or a case's settings) that made it.",
    )
    info.add_argument("dataset", metavar="FILE", help="a NetCDF file written by flexmech")
    return parser


def _simulate(args) -> int:
    check_output(args.output)  # before computing
    ds = simulate(
        linkage=args.linkage,
        **_case_fields(args),
        cycles=args.cycles,
        integrator=args.integrator,
        steps_per_cycle=args.steps_per_cycle,
        dt=args.dt,
        samples_per_cycle=args.samples_per_cycle,
        model=args.model,
        rho_inf=args.rho_inf,
    )
    write_dataset(ds, args.output)
    cycles = ds.attrs["cycles"]
    for name in ("midpoint_deflection", "rocker_midpoint_deflection", "crank_torque"):
        if name in ds:  # the first elastic link's; a rigid linkage's torque
            break
    peak = float(abs(ds[name]).max())
    what = f"{name.replace('_', ' ')}| {peak:.6g} {ds[name].attrs['units']}"
    print(f"wrote {args.output}: peak |{what} over {cycles:g} revolutions")
    return 0


def _grid(args) -> int:
    config = load_config(args.config)
    # Both outputs before computing: each a regular file or absent, neither the config.
    out = check_output(args.output, inputs=[args.config])
    listing = check_output(out.with_name(out.stem + "_failed_cases.csv"), inputs=[args.config])
    ds = grid.run(config)
    write_dataset(ds, out, case_dims=grid.CASE_COORDS, inputs=[args.config])
    failed = write_failures(ds, list(grid.CASE_COORDS), listing)
    print(f"wrote {out}: {len(grid.cases(config))} cases")
    if failed:
        print(f"flexmech: {failed} case(s) failed, listed in {listing}", file=sys.stderr)
        return 1
    return 0


def parse_range(name: str, text: str):
    """'a:b:count' -> {linspace: [a, b, count]}; 'a,b,c' -> [a, b, c]; 'a' -> [a].

    Each number follows the one rule of ``flexmech.model.checks`` (plain decimal or
    scientific notation, no spaces; a count may be written 9, 9.0 or 9e0). The values
    are checked further (each once, each a valid mechanism) by the sweep.

    Parameters
    ----------
    name : str
        The sweep parameter, for the message (e.g. ``"omega2"``).
    text : str
        The range as given on the command line, in the parameter's SI unit.

    Returns
    -------
    dict or list of float
        A sweep axis spec (``flexmech.studies.axes.axis``): ``{"linspace": [a, b,
        count]}`` or the list of values.

    Raises
    ------
    ParameterError
        If ``text`` is none of the three forms, or a number in it is not of the rule.
    """
    what = {**FIELD_DESCRIPTIONS, **FOUR_BAR_FIELDS}.get(name, name)
    if not isinstance(text, str):  # argparse gives [] for --omega2=--
        raise ParameterError(
            f"{name} = {text!r} is not allowed: give start:stop:count, a comma-separated list, "
            "or one number"
        )
    if ":" in text:
        parts = text.split(":")
        if len(parts) != 3:
            raise ParameterError(
                f"{name} = {text!r} is not allowed: give start:stop:count, a comma-separated "
                "list, or one number"
            )
        start, stop, count = parts
        return {
            "linspace": [
                real(f"{name} start", start, what),
                real(f"{name} stop", stop, what),
                positive_int(f"{name} count", count, "number of values"),
            ]
        }
    return [real(name, x, what) for x in text.split(",")]


def _sweep(args) -> int:
    inputs = [args.config] if args.config else []
    out = check_output(args.output, inputs=inputs)
    listing = check_output(out.with_name(out.stem + "_failed_cases.csv"), inputs=inputs)
    ranges = {
        f: parse_range(f, getattr(args, f))
        for f in sweep.SWEEP_PARAMETERS
        if getattr(args, f) is not None
    }
    if args.config:
        if not args.name:
            raise ParameterError("--config needs --name: the sweep to run")
        if ranges or args.model is not None:
            raise ParameterError(
                "give the ranges and the model in the config or on the command line, not both"
            )
        sw = sweep.Sweep.from_config(load_config(args.config), args.name)
    else:
        if not ranges:
            raise ParameterError(
                "no sweep given: use --config FILE --name NAME, or ranges such as --omega2 30:70:40"
            )
        fields = {k: getattr(args, k) for k in ("branch", "rocker_n_masses")}
        fields = {k: v for k, v in fields.items() if v is not None}
        if "rocker_n_masses" in fields and args.linkage != "four-bar":
            raise ParameterError("--rocker-masses is the four-bar's: give --linkage four-bar")
        checked = FourBar(**fields)  # the four-bar's own checks, its values converted
        sw = sweep.Sweep(
            name=Path(out).stem,
            axes=ranges,
            cycles=args.cycles,
            cases_per_job=args.cases_per_job,
            linkage=args.linkage,
            mechanism={k: getattr(checked, k) for k in fields},
            model=args.model or "nonlinear",
        )
    workers = None
    if args.workers is not None:
        if args.scheduler:
            raise ParameterError(
                "--workers sets the processes of a LocalCluster: it is not allowed with "
                "--scheduler (the scheduler's cluster has its own workers)"
            )
        cores = os.cpu_count() or 1
        workers = positive_int("workers", args.workers, "number of workers")
        if workers > 4 * cores:
            raise ParameterError(
                f"workers = {workers} is not allowed: give at most {4 * cores} worker "
                f"processes (4 per core of this machine's {cores})"
            )
    # dask.distributed takes about a second to import: only this command needs it.
    from .studies import distributed

    ds = distributed.run(sw, out, scheduler=args.scheduler, workers=workers)
    # Always written (a header alone when none failed), as the workflow does: a rerun
    # leaves no earlier list that claims failures.
    failed = sweep.write_failures(ds, listing)
    print(f"wrote {out}: {sw.n_cases} cases")
    if failed:
        print(f"flexmech: {failed} case(s) failed, listed in {listing}", file=sys.stderr)
        return 1
    return 0


def _stability(args) -> int:
    out = check_output(args.output)
    mech = LINKAGE_CLASSES[args.linkage](**_case_fields(args))
    # A monodromy that fails raises SolverError: "flexmech: failed: ...", status 1, no file.
    ds = stability.stability_dataset(mech, args.steps_per_cycle)
    stability.issue_warnings(ds)
    write_dataset(ds, out)
    verdict = "stable" if ds.attrs["stable"] else "UNSTABLE"
    print(
        f"wrote {out}: largest |Floquet multiplier| {float(ds['largest_floquet_modulus']):.6g} "
        f"({verdict})"
    )
    return 0


#: The variables ``info`` summarises, and those each needs beside it.
_SUMMARISED = {
    "midpoint_deflection": (),
    "peak_midpoint_deflection": ("peak_bending_stress",),
    "peak_bending_stress": (),
    "status": (),
}


def _check_summarised(ds, path) -> None:
    """A DatasetError unless the variables ``info`` reads are numeric and complete."""
    for name, needs in _SUMMARISED.items():
        if name not in ds:
            continue
        if ds[name].dtype.kind not in "biuf":
            raise DatasetError(
                f"{path}: variable {name!r} holds {ds[name].dtype} values, not numbers: not a "
                "dataset flexmech wrote"
            )
        for other in needs:
            if other not in ds:
                raise DatasetError(
                    f"{path}: variable {name!r} without {other!r}: not a dataset flexmech wrote"
                )


#: The settings a case dataset records in place of a config, in the order printed.
_CASE_SETTINGS = ("integrator", "model", "cycles", "samples_per_cycle", "rho_inf")


def _print_provenance(attrs) -> None:
    """What made a dataset: the flexmech version, its commit and date, the libraries."""
    print(
        f"  made by flexmech {attrs['flexmech_version']} "
        f"({attrs.get('flexmech_git_commit', 'unknown')})"
    )
    print(f"  date_created: {attrs.get('date_created', 'unknown')} (of the source, not the run)")
    print(
        "  with "
        + ", ".join(f"{lib} {attrs.get(f'{lib}_version', 'unknown')}" for lib in LIBRARIES)
    )


def _print_config(attrs) -> None:
    """The config that made a dataset (a workflow's or a sweep's), or a case's settings."""
    for key, what in (("flexmech_config", "config"), ("sweep", "sweep")):
        if key in attrs:
            try:  # as YAML, the form of the workflow's results/config.yaml
                text = yaml.safe_dump(json.loads(attrs[key]), sort_keys=True)
            except (TypeError, ValueError):
                text = f"{attrs[key]}\n"
            print(f"  {what} ({key}):")
            print(textwrap.indent(text, "    "), end="")
            return
    settings = [f"{k} = {attrs[k]}" for k in _CASE_SETTINGS if k in attrs]
    print(f"  config: none recorded; settings: {', '.join(settings) or 'none recorded'}")


def _info(args) -> int:
    ds = read_dataset(args.dataset)
    _check_summarised(ds, args.dataset)
    print(f"{args.dataset}: {ds.attrs.get('title', '')}")
    print(f"  dimensions: {', '.join(f'{k}={v}' for k, v in ds.sizes.items())}")
    _print_provenance(ds.attrs)
    for link in ("", "rocker_"):  # the coupler's, an elastic rocker's
        who = "the rocker's " if link else ""
        if f"{link}midpoint_deflection" in ds:
            peak = float(abs(ds[f"{link}midpoint_deflection"]).max())
            print(f"  {who}peak |midpoint deflection|: {peak:.6g} m")
        if f"peak_{link}midpoint_deflection" in ds:
            peak = float(ds[f"peak_{link}midpoint_deflection"].max())
            stress = float(ds[f"peak_{link}bending_stress"].max())
            print(f"  {who}largest peak |midpoint deflection|: {peak:.6g} m")
            print(f"  {who}largest peak |bending stress|: {stress:.6g} Pa")
    if "status" in ds:
        print(f"  failed cases: {int((ds['status'] != 0).sum())}")
    if "warnings" in ds.attrs:
        print(f"  warnings: {ds.attrs['warnings']}")
    _print_config(ds.attrs)
    return 0


def _show_warning(message, category, filename, lineno, file=None, line=None):
    print(f"flexmech: warning: {message}", file=sys.stderr)


def main(argv=None) -> int:
    """Run the ``flexmech`` command; exit status 0 ok, 1 a failed run or cases, 2 bad input.

    Every failure is one line on stderr: ``flexmech: error: ...`` (bad input, status 2),
    ``flexmech: failed: ...`` (status 1) or ``flexmech: interrupted`` (Ctrl-C, status
    130); a closed stdout (``flexmech info FILE | head``) ends the command quietly.

    Parameters
    ----------
    argv : list of str, optional
        The arguments (default: ``sys.argv[1:]``).

    Returns
    -------
    int
        The exit status.
    """
    args = build_parser().parse_args(argv)
    warnings.showwarning = _show_warning
    try:
        status = {
            "simulate": _simulate,
            "grid": _grid,
            "sweep": _sweep,
            "stability": _stability,
            "info": _info,
        }[args.command](args)
        sys.stdout.flush()  # here, so that a closed pipe is caught below
        return status
    except (ParameterError, DatasetError) as exc:
        print(f"flexmech: error: {exc}", file=sys.stderr)
        return 2
    except SolverError as exc:
        print(f"flexmech: failed: {exc}", file=sys.stderr)
        return 1
    except MemoryError:
        print(
            "flexmech: failed: not enough memory for this run (give fewer cases, masses or steps)",
            file=sys.stderr,
        )
        return 1
    except KeyboardInterrupt:
        print("flexmech: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        # The reader of stdout has gone (e.g. `| head`): nothing more is wanted. Point stdout
        # at devnull so that the interpreter's own flush at exit raises nothing.
        _drop_stdout()
        return 141


def _drop_stdout() -> None:
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        os.close(devnull)
    except (OSError, ValueError, AttributeError):
        pass  # stdout is not a file (captured in process): nothing is flushed at exit


if __name__ == "__main__":
    sys.exit(main())
