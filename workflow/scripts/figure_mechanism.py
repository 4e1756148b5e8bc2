"""Rule figure_mechanism: Figure 3.1, the mechanism and its properties (from the config)."""

from flexmech.model.mechanism import Mechanism
from flexmech.plots.chapter3 import plot_mechanism
from flexmech.plots.common import save
from flexmech.rules import job

with job(snakemake) as smk:  # noqa: F821
    save(plot_mechanism(Mechanism(**smk.config["mechanism"])), [smk.output.png, smk.output.pdf])
