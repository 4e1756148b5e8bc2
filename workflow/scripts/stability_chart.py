"""Rule stability_chart: the largest Floquet modulus over one chart of the config."""

from flexmech.io.storage import write_dataset
from flexmech.rules import job
from flexmech.studies import stability

with job(snakemake) as smk:  # noqa: F821
    name = smk.wildcards.chart
    write_dataset(
        stability.chart(name, smk.config["stability_charts"][name], smk.config["mechanism"]),
        smk.output[0],
    )
