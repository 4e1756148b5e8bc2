# Design-space sweeps of config["sweeps"]: chunks of cases, a lazy dask merge, maps.


rule sweep_chunk:
    input:
        rules.warm_numba_cache.output,
    output:
        "results/sweeps/{sweep}/parts/chunk_{chunk}.nc",
    threads: 2
    params:
        step="sweep_chunk",
    log:
        "results/logs/sweep_{sweep}_chunk_{chunk}.log",
    conda:
        "../envs/flexmech.yaml"
    script:
        "../scripts/step.py"


rule sweep_collect:
    input:
        sweep_parts,
    output:
        "results/sweeps/{sweep}/summary.nc",
    params:
        step="sweep_collect",
    log:
        "results/logs/sweep_{sweep}_collect.log",
    conda:
        "../envs/flexmech.yaml"
    script:
        "../scripts/step.py"


rule sweep_histories:
    input:
        rules.warm_numba_cache.output,
    output:
        "results/sweeps/{sweep}/histories.nc",
    params:
        step="sweep_histories",
    log:
        "results/logs/sweep_{sweep}_histories.log",
    conda:
        "../envs/flexmech.yaml"
    script:
        "../scripts/step.py"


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
    params:
        step="design_map",
    log:
        "results/logs/design_map_{sweep}.log",
    conda:
        "../envs/flexmech.yaml"
    script:
        "../scripts/step.py"


rule stability_chart:
    input:
        rules.warm_numba_cache.output,
    output:
        "results/stability/{chart}.nc",
    params:
        step="stability_chart",
    log:
        "results/logs/stability_{chart}.log",
    conda:
        "../envs/flexmech.yaml"
    script:
        "../scripts/step.py"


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
    params:
        step="stability_figure",
    log:
        "results/logs/stability_figure_{chart}.log",
    conda:
        "../envs/flexmech.yaml"
    script:
        "../scripts/step.py"
