"""Rule stability_figure: a stability chart, from its dataset."""

from flexmech.io.storage import read_dataset
from flexmech.plots.common import save
from flexmech.plots.stability import plot_stability_chart
from flexmech.rules import job

with job(snakemake) as smk:  # noqa: F821
    save(
        plot_stability_chart(read_dataset(smk.input[0]), smk.wildcards.chart),
        [smk.output.png, smk.output.pdf],
    )
