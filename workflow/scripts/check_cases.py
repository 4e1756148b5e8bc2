"""Rule check_cases: fail the run, after the dataset is written, if any case failed."""

from pathlib import Path

from flexmech.rules import check_failures, job

with job(snakemake) as smk:  # noqa: F821
    check_failures(smk.input.failures)
    Path(smk.output[0]).touch()
