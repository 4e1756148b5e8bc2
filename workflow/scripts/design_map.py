"""Rule design_map: the design maps of a sweep, from its summary."""

from flexmech.io.storage import read_dataset
from flexmech.plots.common import save
from flexmech.plots.maps import plot_design_map
from flexmech.rules import job

with job(snakemake) as smk:  # noqa: F821
    save(
        plot_design_map(read_dataset(smk.input[0]), smk.wildcards.sweep),
        [smk.output.png, smk.output.pdf],
    )
