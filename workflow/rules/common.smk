# Helpers shared by the rules: config validation, the chunks of the grid, the figures.
from snakemake.utils import validate

from flexmech.plots.chapter3 import CHAPTER3
from flexmech.studies.config import validate_config
from flexmech.studies.grid import n_chunks
from flexmech.studies.sweep import Sweep

validate(config, schema="../schemas/config.schema.json")
validate_config(config)

CHUNKS = [f"{k:04d}" for k in range(n_chunks(config))]
FIGURES = config.get("figures", list(CHAPTER3))


wildcard_constraints:
    chunk=r"\d{4}",
    fig=r"fig3_\d\d",


SWEEPS = {name: Sweep.from_config(config, name) for name in config.get("sweeps", {})}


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
        if config["sweeps"][name].get("map", False):
            out += [f"results/figures/design_map_{name}.{ext}" for ext in ("png", "pdf")]
    return out


CHARTS = list(config.get("stability_charts", {}))


wildcard_constraints:
    chart="|".join(CHARTS) or "no-chart",


def stability_files():
    return [f for c in CHARTS for f in (f"results/stability/{c}.nc", f"results/figures/stability_{c}.png", f"results/figures/stability_{c}.pdf")]


def validation_parts():
    speeds = config.get("validation", {}).get("grid", {}).get("omega2", config["grid"]["omega2"])
    return [f"results/validation/galerkin_{i}.nc" for i in range(len(speeds))]


def steady_state_files():
    return ["results/datasets/steady_state.nc", "results/figures/steady_state.png"] if "steady_state" in config else []


def figure_files():
    return expand("results/figures/{fig}.{ext}", fig=FIGURES, ext=("png", "pdf"))


def figure_caption(wildcards):
    spec = CHAPTER3[wildcards.fig]
    return f"Figure {spec.number}. {spec.caption}"
