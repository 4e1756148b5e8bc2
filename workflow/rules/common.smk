# Helpers shared by the rules: config validation, the chunks of the grid, the figures.
from snakemake.utils import validate

from flexmech.figures import CHAPTER3
from flexmech.study import n_chunks, validate_config

validate(config, schema="../schemas/config.schema.json")
validate_config(config)

CHUNKS = [f"{k:04d}" for k in range(n_chunks(config))]
FIGURES = config.get("figures", list(CHAPTER3))


wildcard_constraints:
    chunk=r"\d{4}",
    fig=r"fig3_\d\d",


def figure_files():
    return expand("results/figures/{fig}.{ext}", fig=FIGURES, ext=("png", "pdf"))


def figure_caption(wildcards):
    spec = CHAPTER3[wildcards.fig]
    return f"Figure {spec.number}. {spec.caption}"
