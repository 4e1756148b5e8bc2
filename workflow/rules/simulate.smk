# Fan the grid out in chunks of cases, then merge the parts into one dataset.


rule warm_numba_cache:
    # Compile the kernels once, before parallel jobs would all compile (and race on
    # numba's cache) at the same time.
    output:
        "results/logs/numba_cache.warm",
    params:
        step="warm",
    log:
        "results/logs/warm_numba_cache.log",
    conda:
        "../envs/flexmech.yaml"
    script:
        "../scripts/step.py"


rule simulate_chunk:
    input:
        rules.warm_numba_cache.output,
    output:
        "results/cases/chunk_{chunk}.nc",
    params:
        step="chunk",
    log:
        "results/logs/simulate_chunk_{chunk}.log",
    conda:
        "../envs/flexmech.yaml"
    script:
        "../scripts/step.py"


rule collect:
    input:
        expand("results/cases/chunk_{chunk}.nc", chunk=CHUNKS),
    output:
        dataset="results/datasets/chapter3.nc",
        failures="results/datasets/chapter3_failed_cases.csv",
    params:
        step="collect",
    log:
        "results/logs/collect.log",
    conda:
        "../envs/flexmech.yaml"
    script:
        "../scripts/step.py"


rule check_cases:
    # Fails the run, after the dataset and its list of failed cases are written, when any
    # case failed: nothing failed passes silently.
    input:
        "results/datasets/chapter3_failed_cases.csv",
    output:
        "results/logs/all_cases_ok",
    params:
        step="check",
    log:
        "results/logs/check_cases.log",
    conda:
        "../envs/flexmech.yaml"
    script:
        "../scripts/step.py"


rule config_record:
    output:
        report("results/config.yaml", caption="../report/config.rst", category="Configuration"),
    params:
        step="config",
    log:
        "results/logs/config_record.log",
    conda:
        "../envs/flexmech.yaml"
    script:
        "../scripts/step.py"
