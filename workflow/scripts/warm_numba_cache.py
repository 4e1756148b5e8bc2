"""Rule warm_numba_cache: compile every kernel once, before parallel jobs would race."""

from pathlib import Path

from flexmech.rules import job
from flexmech.solve.warm import warm_up

with job(snakemake) as smk:  # noqa: F821
    warm_up()
    Path(smk.output[0]).touch()
