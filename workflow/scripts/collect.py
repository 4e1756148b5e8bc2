"""Rule collect: the chunks of the grid into one dataset, and the table of failed cases."""

from flexmech.rules import job
from flexmech.studies import grid

with job(snakemake) as smk:  # noqa: F821
    grid.write_collected(smk.config, list(smk.input), smk.output.dataset, smk.output.failures)
