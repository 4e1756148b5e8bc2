# Helpers shared by the rules: config validation, the chunks of the grid, the figures.
# The schema fills in every default (config/README.md lists them), so optional keys are
# read by plain indexing below; only steady_state is looked for, its presence switches it on.
from snakemake.utils import validate

from flexmech.plots.chapter3 import CHAPTER3
from flexmech.studies.config import validate_config
from flexmech.studies.grid import n_chunks
from flexmech.studies.sweep import Sweep

validate(config, schema="../schemas/config.schema.yaml")
validate_config(config)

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
    speeds = config["validation"].get("grid", {}).get("omega2", config["grid"]["omega2"])
    return [f"results/validation/galerkin_{i}.nc" for i in range(len(speeds))]


def steady_state_files():
    return ["results/datasets/steady_state.nc", "results/figures/steady_state.png"] if "steady_state" in config else []


def figure_files():
    return expand("results/figures/{fig}.{ext}", fig=FIGURES, ext=("png", "pdf"))


def figure_caption(wildcards):
    spec = CHAPTER3[wildcards.fig]
    return f"Figure {spec.number}. {spec.caption}"
