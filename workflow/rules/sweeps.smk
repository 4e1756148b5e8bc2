# Design-space sweeps of config["sweeps"]: chunks of cases, a lazy dask merge, maps.


rule sweep_chunk:
    input:
        rules.warm_numba_cache.output,
    output:
        "results/sweeps/{sweep}/parts/chunk_{chunk}.nc",
    threads: 2
    log:
        "results/logs/sweep_{sweep}_chunk_{chunk}.log",
    conda:
        "../envs/flexmech.yaml"
    script:
        "../scripts/sweep_chunk.py"


rule sweep_collect:
    input:
        sweep_parts,
    output:
        "results/sweeps/{sweep}/summary.nc",
    log:
        "results/logs/sweep_{sweep}_collect.log",
    conda:
        "../envs/flexmech.yaml"
    script:
        "../scripts/sweep_collect.py"


rule sweep_histories:
    input:
        rules.warm_numba_cache.output,
    output:
        "results/sweeps/{sweep}/histories.nc",
    log:
        "results/logs/sweep_{sweep}_histories.log",
    conda:
        "../envs/flexmech.yaml"
    script:
        "../scripts/sweep_histories.py"


rule design_map:
    input:
        "results/sweeps/{sweep}/summary.nc",
    output:
        png=report(
            "results/figures/design_map_{sweep}.png",
            caption="../report/design_map.rst",
            category="Design maps",
            labels={"sweep": "{sweep}"},
        ),
        pdf="results/figures/design_map_{sweep}.pdf",
    log:
        "results/logs/design_map_{sweep}.log",
    conda:
        "../envs/flexmech.yaml"
    script:
        "../scripts/design_map.py"


rule stability_chart:
    input:
        rules.warm_numba_cache.output,
    output:
        "results/stability/{chart}.nc",
    log:
        "results/logs/stability_{chart}.log",
    conda:
        "../envs/flexmech.yaml"
    script:
        "../scripts/stability_chart.py"


rule stability_figure:
    input:
        "results/stability/{chart}.nc",
    output:
        png=report(
            "results/figures/stability_{chart}.png",
            caption="../report/stability.rst",
            category="Dynamic stability",
            labels={"chart": "{chart}"},
        ),
        pdf="results/figures/stability_{chart}.pdf",
    log:
        "results/logs/stability_figure_{chart}.log",
    conda:
        "../envs/flexmech.yaml"
    script:
        "../scripts/stability_figure.py"
