"""Rule validation_convergence: convergence in n and in the time step."""

from flexmech.io.storage import write_dataset
from flexmech.rules import job
from flexmech.studies import validation

with job(snakemake) as smk:  # noqa: F821
    write_dataset(validation.convergence(smk.config), smk.output[0])
