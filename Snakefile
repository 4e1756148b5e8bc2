# flexmech: regenerate Chapter 3 of Çömen (2011), its datasets and figures.
#   snakemake --cores all                       (or: make figures)
#   snakemake --cores all --report results/report.html
from snakemake.utils import min_version

min_version("8.0")


# A config file given with --configfile replaces config/config.yaml, never merges into
# it (config/README.md, "Overriding the configuration").
if not workflow.overwrite_configfiles:

    configfile: "config/config.yaml"


report: "workflow/report/workflow.rst"


include: "workflow/rules/common.smk"
include: "workflow/rules/simulate.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/sweeps.smk"
include: "workflow/rules/validation.smk"
include: "workflow/rules/four_bar.smk"
include: "workflow/rules/manifest.smk"


rule all:
    input:
        "results/datasets/chapter3.nc",
        "results/logs/all_cases_ok",
        "results/config.yaml",
        figure_files(),
        sweep_files(),
        stability_files(),
        validation_files(),
        steady_state_files(),
        four_bar_files(),
        "results/MANIFEST.sha256",
    default_target: True
