# Helpers shared by the rules: config validation, the chunks of the grid, the figures.
# The schema fills in every default (config/README.md lists them), so optional keys are
# read by plain indexing below; only steady_state and four_bar are looked for, their presence
# switches them on.
import os
import sys

from snakemake.utils import validate

from flexmech.errors import ParameterError
from flexmech.plots.chapter3 import CHAPTER3
from flexmech.rules import blas_environment
from flexmech.studies.config import validate_config, validation_grid
from flexmech.studies.grid import n_chunks
from flexmech.studies.sweep import Sweep

# flexmech checks every section first (one line naming the bad key, also in a dry run),
# then Snakemake's own validation of the same schema.
try:
    validate_config(config)
except ParameterError as exc:
    sys.exit(f"flexmech: error: {exc}")
validate(config, schema="../schemas/config.schema.yaml")

# The jobs inherit this: their LAPACK results are then the same bits on every x86-64
# machine (flexmech.rules.blas_environment); one the user set is kept.
for key, value in blas_environment().items():
    os.environ.setdefault(key, value)

CHUNKS = [f"{k:04d}" for k in range(n_chunks(config))]
FIGURES = config["figures"]


wildcard_constraints:
    chunk=r"\d{4}",
    fig=r"fig3_\d\d",


SWEEPS = {name: Sweep.from_config(config, name) for name in config["sweeps"]}


wildcard_constraints:
    sweep="|".join(SWEEPS) or "no-sweep",


def sweep_parts(wildcards):
    sw = SWEEPS[wildcards.sweep]
    return [f"results/sweeps/{wildcards.sweep}/parts/chunk_{k:04d}.nc" for k in range(sw.n_chunks)]


def sweep_files():
    out = []
    for name, sw in SWEEPS.items():
        out.append(f"results/sweeps/{name}/summary.nc")
        if sw.histories:
            out.append(f"results/sweeps/{name}/histories.nc")
        if config["sweeps"][name]["map"]:
            out += [f"results/figures/design_map_{name}.{ext}" for ext in ("png", "pdf")]
    return out


CHARTS = list(config["stability_charts"])


wildcard_constraints:
    chart="|".join(CHARTS) or "no-chart",


def stability_files():
    return [f for c in CHARTS for f in (f"results/stability/{c}.nc", f"results/figures/stability_{c}.png", f"results/figures/stability_{c}.pdf")]


def validation_parts():
    # validation.grid has no default: absent (or without omega2), the Chapter 3 speeds.
    speeds = validation_grid(config)["omega2"]
    return [f"results/validation/galerkin_{i}.nc" for i in range(len(speeds))]


def fe_enabled():
    return config["validation"]["enabled"] and config["validation"]["fe"]["enabled"]


def fe_parts():
    speeds = validation_grid(config)["omega2"]
    return [f"results/validation/fe_{i}.nc" for i in range(len(speeds))]


def fe_files():
    if not fe_enabled():
        return []
    return [
        "results/datasets/fe_comparison.nc",
        "results/validation/fe_comparison.csv",
        "results/figures/fe_comparison.png",
        "results/figures/fe_comparison.pdf",
    ]


def validation_files():
    if not config["validation"]["enabled"]:
        return []
    return ["results/datasets/validation.nc", *fe_files()]


def steady_state_files():
    return ["results/datasets/steady_state.nc", "results/figures/steady_state.png"] if "steady_state" in config else []


def four_bar_files():
    if "four_bar" not in config:
        return []
    figures = [f"results/figures/four_bar_{k}.{ext}" for k in ("mechanism", "midpoint") for ext in ("png", "pdf")]
    return ["results/datasets/four_bar.nc", *figures]


def figure_files():
    return expand("results/figures/{fig}.{ext}", fig=FIGURES, ext=("png", "pdf"))


def figure_caption(wildcards):
    spec = CHAPTER3[wildcards.fig]
    return f"Figure {spec.number}. {spec.caption}"


def manifest_files():
    # Every dataset, table and figure the workflow writes under results/ (not the logs):
    # the parts of the parallel jobs too, which the final files were made from.
    files = [
        "results/datasets/chapter3.nc",
        "results/datasets/chapter3_failed_cases.csv",
        "results/config.yaml",
        *expand("results/cases/chunk_{chunk}.nc", chunk=CHUNKS),
        *figure_files(),
        *sweep_files(),
        *stability_files(),
    ]
    for name, sw in SWEEPS.items():
        files += [f"results/sweeps/{name}/parts/chunk_{k:04d}.nc" for k in range(sw.n_chunks)]
    if config["validation"]["enabled"]:
        files += [
            "results/datasets/validation.nc",
            "results/validation/summary.csv",
            "results/figures/validation.png",
            "results/figures/validation.pdf",
            "results/validation/convergence.nc",
            *validation_parts(),
        ]
    if fe_enabled():
        files += [*fe_files(), *fe_parts()]
    if "steady_state" in config:
        files += ["results/datasets/steady_state.nc", "results/figures/steady_state.png", "results/figures/steady_state.pdf"]
    return files + four_bar_files()
