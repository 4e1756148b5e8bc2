"""Rule validation_galerkin: the Galerkin model against the lumped limit, one crank speed."""

from flexmech.io.storage import write_dataset
from flexmech.rules import job
from flexmech.studies import validation

with job(snakemake) as smk:  # noqa: F821
    write_dataset(validation.galerkin_part(smk.config, int(smk.wildcards.index)), smk.output[0])
