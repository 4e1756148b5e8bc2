# The validation report: convergence in n and in the time step, a Galerkin model, and the
# lumped models against a finite-element beam.


rule validation_convergence:
    input:
        rules.warm_numba_cache.output,
    output:
        "results/validation/convergence.nc",
    log:
        "results/logs/validation_convergence.log",
    conda:
        "../envs/flexmech.yaml"
    script:
        "../scripts/validation_convergence.py"


rule validation_galerkin:
    # One job per crank speed of the grid: the Galerkin model is plain scipy, ~1.4 s a case.
    input:
        rules.warm_numba_cache.output,
    output:
        "results/validation/galerkin_{index}.nc",
    wildcard_constraints:
        index=r"\d+",
    log:
        "results/logs/validation_galerkin_{index}.log",
    conda:
        "../envs/flexmech.yaml"
    script:
        "../scripts/validation_galerkin.py"


rule validation:
    input:
        "results/validation/convergence.nc",
        validation_parts(),
    output:
        dataset="results/datasets/validation.nc",
        table=report("results/validation/summary.csv", caption="../report/validation_table.rst", category="Validation"),
        png=report("results/figures/validation.png", caption="../report/validation.rst", category="Validation"),
        pdf="results/figures/validation.pdf",
    log:
        "results/logs/validation.log",
    conda:
        "../envs/flexmech.yaml"
    script:
        "../scripts/validation.py"


rule validation_fe:
    # One job per crank speed of the grid: the FE beam takes ~1-3 s a case.
    input:
        rules.warm_numba_cache.output,
    output:
        "results/validation/fe_{index}.nc",
    wildcard_constraints:
        index=r"\d+",
    log:
        "results/logs/validation_fe_{index}.log",
    conda:
        "../envs/flexmech.yaml"
    script:
        "../scripts/validation_fe.py"


rule fe_comparison:
    input:
        fe_parts(),
    output:
        dataset="results/datasets/fe_comparison.nc",
        table=report("results/validation/fe_comparison.csv", caption="../report/fe_comparison_table.rst", category="Validation"),
        png=report("results/figures/fe_comparison.png", caption="../report/fe_comparison.rst", category="Validation"),
        pdf="results/figures/fe_comparison.pdf",
    log:
        "results/logs/fe_comparison.log",
    conda:
        "../envs/flexmech.yaml"
    script:
        "../scripts/fe_comparison.py"


rule steady_state:
    input:
        rules.warm_numba_cache.output,
    output:
        dataset="results/datasets/steady_state.nc",
        png=report("results/figures/steady_state.png", caption="../report/steady_state.rst", category="Steady state"),
        pdf="results/figures/steady_state.pdf",
    log:
        "results/logs/steady_state.log",
    conda:
        "../envs/flexmech.yaml"
    script:
        "../scripts/steady_state.py"
