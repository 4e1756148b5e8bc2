# One job per figure of Chapter 3, each a function of the dataset (3.1: of the config).


rule figure_mechanism:
    output:
        png=report(
            "results/figures/fig3_01.png",
            caption="../report/figure.rst",
            category="Chapter 3",
            labels={"figure": "3.1"},
        ),
        pdf="results/figures/fig3_01.pdf",
    params:
        caption="Figure 3.1. Mechanism with significant properties",
    log:
        "results/logs/figure_fig3_01.log",
    conda:
        "../envs/flexmech.yaml"
    script:
        "../scripts/figure_mechanism.py"


rule figure_response:
    input:
        "results/datasets/chapter3.nc",
    output:
        png=report(
            "results/figures/{fig}.png",
            caption="../report/figure.rst",
            category="Chapter 3",
            labels={"figure": "{fig}"},
        ),
        pdf="results/figures/{fig}.pdf",
    wildcard_constraints:
        fig=r"fig3_(0[2-9]|1[0-5])",
    params:
        caption=figure_caption,
    log:
        "results/logs/figure_{fig}.log",
    conda:
        "../envs/flexmech.yaml"
    script:
        "../scripts/figure_response.py"
