"""Rule sweep_collect: a sweep's summary parts, collected lazily and streamed to one file."""

from flexmech.rules import job
from flexmech.studies import sweep

with job(snakemake) as smk:  # noqa: F821
    sweep.write_collected(list(smk.input), smk.output[0])
