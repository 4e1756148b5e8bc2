"""Rule manifest: results/MANIFEST.sha256, the SHA-256 of every file the workflow wrote."""

from flexmech.io.storage import write_manifest
from flexmech.rules import job

with job(snakemake) as smk:  # noqa: F821
    write_manifest(smk.output[0], list(smk.input))
