"""Rule fe_comparison: the FE comparison's dataset, table and figure."""

from flexmech.io.storage import read_dataset, write_dataset, write_text
from flexmech.plots.common import save
from flexmech.plots.fidelity import plot_fidelity
from flexmech.rules import job
from flexmech.studies import fidelity

with job(snakemake) as smk:  # noqa: F821
    ds = fidelity.finish([read_dataset(p) for p in smk.input])
    write_dataset(ds, smk.output.dataset)
    write_text(smk.output.table, fidelity.table(ds))
    save(plot_fidelity(ds), [smk.output.png, smk.output.pdf])
