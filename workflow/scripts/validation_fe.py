"""Rule validation_fe: the lumped models against the FE beam, one crank speed."""

from flexmech.io.storage import write_dataset
from flexmech.rules import job
from flexmech.studies import fidelity

with job(snakemake) as smk:  # noqa: F821
    write_dataset(fidelity.part(smk.config, int(smk.wildcards.index)), smk.output[0])
