# Every rule runs one step of flexmech.workflow, named by its params.step.
from flexmech.workflow import run

run(snakemake)  # noqa: F821
