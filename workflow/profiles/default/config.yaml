# Default profile (picked up by Snakemake from workflow/profiles/default).
cores: all
rerun-incomplete: true
printshellcmds: true
