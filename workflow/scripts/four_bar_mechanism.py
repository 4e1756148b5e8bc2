"""Rule four_bar_mechanism: the four-bar study's mechanism and properties (from the config)."""

from flexmech.plots.common import save
from flexmech.plots.four_bar import plot_four_bar
from flexmech.rules import job
from flexmech.studies.four_bar import study_mechanism

with job(snakemake) as smk:  # noqa: F821
    save(plot_four_bar(study_mechanism(smk.config)), [smk.output.png, smk.output.pdf])
