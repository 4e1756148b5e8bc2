"""Rule four_bar_histories: the four-bar study's coupler histories at its speeds."""

from flexmech.io.storage import write_dataset
from flexmech.rules import job
from flexmech.studies.four_bar import study_histories

with job(snakemake) as smk:  # noqa: F821
    write_dataset(study_histories(smk.config), smk.output[0])
