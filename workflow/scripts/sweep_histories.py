"""Rule sweep_histories: the full histories of the cases a sweep's filter selects."""

from flexmech.io.storage import write_dataset
from flexmech.rules import job
from flexmech.studies import sweep

with job(snakemake) as smk:  # noqa: F821
    write_dataset(
        sweep.histories(sweep.Sweep.from_config(smk.config, smk.wildcards.sweep)), smk.output[0]
    )
