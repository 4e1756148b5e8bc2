"""Rule figure_response: one of Figures 3.2-3.15, from the Chapter 3 dataset."""

from flexmech.io.storage import read_dataset
from flexmech.plots.chapter3 import CHAPTER3, plot_histories
from flexmech.plots.common import save
from flexmech.rules import job

with job(snakemake) as smk:  # noqa: F821
    fig = plot_histories(
        read_dataset(smk.input[0]), CHAPTER3[smk.wildcards.fig], smk.config["figure_n_masses"]
    )
    save(fig, [smk.output.png, smk.output.pdf])
