"""Rule config_record: the config that made the results, as YAML."""

from flexmech.rules import job, write_config

with job(snakemake) as smk:  # noqa: F821
    write_config(smk.config, smk.output[0])
