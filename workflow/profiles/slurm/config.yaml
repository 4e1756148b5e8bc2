# SLURM profile: snakemake --profile workflow/profiles/slurm
# Needs the executor plugin in the same environment:
#   .venv/bin/pip install snakemake-executor-plugin-slurm
# Set slurm_account (and a partition if your site wants one) below or with
# --default-resources on the command line.
executor: slurm
jobs: 100
latency-wait: 60
rerun-incomplete: true
printshellcmds: true
default-resources:
  slurm_account: "CHANGE_ME"
  runtime: 30       # minutes per job
  mem_mb: 2000
  cpus_per_task: 2
set-threads:
  sweep_chunk: 8    # numba threads of one sweep chunk (prange over blocks of cases)
set-resources:
  sweep_chunk:
    cpus_per_task: 8
    mem_mb: 4000
