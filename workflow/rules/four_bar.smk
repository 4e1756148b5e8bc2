# The four-bar study of config key four_bar: its mechanism (from the config) and the
# coupler's midpoint histories at a few speeds (a dataset, then its figure). Its design
# map and stability chart are a sweep and a chart of the config (sweeps.smk).


rule four_bar_histories:
    input:
        rules.warm_numba_cache.output,
    output:
        "results/datasets/four_bar.nc",
    log:
        "results/logs/four_bar_histories.log",
    conda:
        "../envs/flexmech.yaml"
    script:
        "../scripts/four_bar_histories.py"


rule four_bar_mechanism:
    output:
        png=report(
            "results/figures/four_bar_mechanism.png",
            caption="../report/four_bar.rst",
            category="Four-bar",
        ),
        pdf="results/figures/four_bar_mechanism.pdf",
    log:
        "results/logs/four_bar_mechanism.log",
    conda:
        "../envs/flexmech.yaml"
    script:
        "../scripts/four_bar_mechanism.py"


rule four_bar_figure:
    input:
        "results/datasets/four_bar.nc",
    output:
        png=report(
            "results/figures/four_bar_midpoint.png",
            caption="../report/four_bar.rst",
            category="Four-bar",
        ),
        pdf="results/figures/four_bar_midpoint.pdf",
    log:
        "results/logs/four_bar_figure.log",
    conda:
        "../envs/flexmech.yaml"
    script:
        "../scripts/four_bar_figure.py"
