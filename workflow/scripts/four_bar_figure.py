"""Rule four_bar_figure: the coupler's midpoint deflection at the study's speeds."""

from flexmech.io.storage import read_dataset
from flexmech.plots.common import save
from flexmech.plots.four_bar import plot_four_bar_histories
from flexmech.rules import job

with job(snakemake) as smk:  # noqa: F821
    save(plot_four_bar_histories(read_dataset(smk.input[0])), [smk.output.png, smk.output.pdf])
