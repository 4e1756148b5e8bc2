"""Rule sweep_chunk: summary measures of one chunk of a sweep, in one parallel kernel call."""

import numba

from flexmech.io.storage import write_dataset
from flexmech.rules import job
from flexmech.studies import sweep

with job(snakemake) as smk:  # noqa: F821
    numba.set_num_threads(max(1, min(smk.threads, numba.config.NUMBA_NUM_THREADS)))
    sw = sweep.Sweep.from_config(smk.config, smk.wildcards.sweep)
    write_dataset(sweep.chunk_summary(sw, int(smk.wildcards.chunk)), smk.output[0])
