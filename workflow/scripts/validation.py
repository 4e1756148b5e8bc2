"""Rule validation: the report's dataset, table and figure."""

from flexmech.io.storage import read_dataset, write_dataset, write_text
from flexmech.plots.common import save
from flexmech.plots.validation import plot_validation
from flexmech.rules import job
from flexmech.studies import validation

with job(snakemake) as smk:  # noqa: F821
    ds = validation.finish([read_dataset(p) for p in smk.input])
    write_dataset(ds, smk.output.dataset)
    write_text(smk.output.table, validation.table(ds))
    save(plot_validation(ds), [smk.output.png, smk.output.pdf])
