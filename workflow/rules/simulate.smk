# Fan the grid out in chunks of cases, then merge the parts into one dataset.


rule warm_numba_cache:
    # Compile the kernels once, before parallel jobs would all compile (and race on
    # numba's cache) at the same time.
    output:
        "results/logs/numba_cache.warm",
    log:
        "results/logs/warm_numba_cache.log",
    conda:
        "../envs/flexmech.yaml"
    script:
        "../scripts/warm_numba_cache.py"


rule simulate_chunk:
    input:
        rules.warm_numba_cache.output,
    output:
        "results/cases/chunk_{chunk}.nc",
    log:
        "results/logs/simulate_chunk_{chunk}.log",
    conda:
        "../envs/flexmech.yaml"
    script:
        "../scripts/simulate_chunk.py"


rule collect:
    input:
        expand("results/cases/chunk_{chunk}.nc", chunk=CHUNKS),
    output:
        dataset="results/datasets/chapter3.nc",
        failures="results/datasets/chapter3_failed_cases.csv",
    log:
        "results/logs/collect.log",
    conda:
        "../envs/flexmech.yaml"
    script:
        "../scripts/collect.py"


rule check_cases:
    # Fails the run when any case failed: nothing failed passes silently. It waits for
    # the dataset, its list of failed cases and the figures (failed cases named, not
    # drawn), so that a failure never keeps the rest from being made.
    input:
        failures="results/datasets/chapter3_failed_cases.csv",
        figures=figure_files(),
    output:
        "results/logs/all_cases_ok",
    log:
        "results/logs/check_cases.log",
    conda:
        "../envs/flexmech.yaml"
    script:
        "../scripts/check_cases.py"


rule config_record:
    output:
        report("results/config.yaml", caption="../report/config.rst", category="Configuration"),
    log:
        "results/logs/config_record.log",
    conda:
        "../envs/flexmech.yaml"
    script:
        "../scripts/config_record.py"
