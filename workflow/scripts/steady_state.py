"""Rule steady_state: the damped steady state of the Chapter 3 cases, and its figure."""

from flexmech.io.storage import write_dataset
from flexmech.plots.common import save
from flexmech.plots.validation import plot_steady_state
from flexmech.rules import job
from flexmech.studies import steady

with job(snakemake) as smk:  # noqa: F821
    ds = steady.chapter3(smk.config)
    write_dataset(ds, smk.output.dataset)
    save(plot_steady_state(ds), [smk.output.png, smk.output.pdf])
