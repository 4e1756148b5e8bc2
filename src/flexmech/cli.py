"""The ``flexmech`` command line."""

from __future__ import annotations

import argparse
import sys

from .parameters import FIELD_DESCRIPTIONS, Mechanism, ParameterError
from .solver import INTEGRATORS, MODELS, SolverError
from .storage import DatasetError

DEFAULTS = Mechanism()


def _add_case_options(parser: argparse.ArgumentParser) -> None:
    case = parser.add_argument_group("case (defaults: the thesis example mechanism)")
    flags = {
        "omega2": "--omega2",
        "mass_ratio": "--mass-ratio",
        "length_ratio": "--length-ratio",
        "n_masses": "--n-masses",
        "L3": "--L3",
        "E": "--E",
        "rho": "--rho",
        "b": "--b",
        "h": "--h",
    }
    for field, flag in flags.items():
        kind = int if field == "n_masses" else float
        default = getattr(DEFAULTS, field)
        case.add_argument(
            flag,
            dest=field,
            type=kind,
            default=default,
            metavar="N" if kind is int else "X",
            help=f"{FIELD_DESCRIPTIONS[field]} (default {default:g})",
        )


def _add_integration_options(parser: argparse.ArgumentParser) -> None:
    run = parser.add_argument_group("integration")
    run.add_argument("--cycles", type=float, default=2.0, help="crank revolutions from rest at theta2 = 0 (default 2)")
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
        type=int,
        default=None,
        metavar="N",
        help="integration steps per revolution, rounded up to a multiple of --samples-per-cycle "
        "(default: rk4 at 80%% of its stability limit, generalized-alpha 4096)",
    )
    steps.add_argument("--dt", type=float, default=None, metavar="S", help="time step [s] instead of --steps-per-cycle")
    run.add_argument(
        "--samples-per-cycle", type=int, default=360, metavar="N", help="stored samples per revolution (default 360: one per degree)"
    )
    run.add_argument("--model", choices=MODELS, default="nonlinear", help="all terms of eq. 2.79, or linearised in v (default nonlinear)")
    run.add_argument(
        "--rho-inf", type=float, default=0.9, metavar="X", help="generalized-alpha spectral radius at infinite step, in [0, 1] (default 0.9)"
    )


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="flexmech",
        description="Dynamics of the slider-crank mechanism with an elastic coupler (Çömen 2011). "
        "All quantities in SI units.",
    )
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    sim = sub.add_parser(
        "simulate",
        help="simulate one case from rest and write its NetCDF dataset",
        description="Simulate one case from rest at theta2 = 0 and write its dataset (NetCDF-4, "
        "names and units of CONVENTIONS.md).",
    )
    _add_case_options(sim)
    _add_integration_options(sim)
    sim.add_argument("--output", "-o", required=True, metavar="FILE", help="NetCDF file to write, e.g. case.nc")
    return parser


def _simulate(args) -> int:
    from .simulation import simulate
    from .storage import check_writable, write_dataset

    check_writable(args.output)  # before computing
    ds = simulate(
        omega2=args.omega2,
        mass_ratio=args.mass_ratio,
        length_ratio=args.length_ratio,
        n_masses=args.n_masses,
        L3=args.L3,
        E=args.E,
        rho=args.rho,
        b=args.b,
        h=args.h,
        cycles=args.cycles,
        integrator=args.integrator,
        steps_per_cycle=args.steps_per_cycle,
        dt=args.dt,
        samples_per_cycle=args.samples_per_cycle,
        model=args.model,
        rho_inf=args.rho_inf,
    )
    write_dataset(ds, args.output)
    peak = float(abs(ds["midpoint_deflection"]).max())
    print(f"wrote {args.output}: peak |midpoint deflection| {peak:.6g} m over {args.cycles:g} revolutions")
    return 0


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return {"simulate": _simulate}[args.command](args)
    except (ParameterError, DatasetError) as exc:
        print(f"flexmech: error: {exc}", file=sys.stderr)
        return 2
    except SolverError as exc:
        print(f"flexmech: failed: {exc}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
