"""Rule simulate_chunk: the cases of one chunk of the Chapter 3 grid."""

from flexmech.rules import job
from flexmech.studies import grid

with job(snakemake) as smk:  # noqa: F821
    grid.write_chunk(smk.config, int(smk.wildcards.chunk), smk.output[0])
