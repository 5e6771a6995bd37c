# Snakemake profile for a SLURM cluster (Snakemake 7.19 to 7.32, Debian 12's
# 7.21: built-in SLURM support). Snakemake 8 and later: replace `slurm: true`
# by `executor: slurm` (pip/conda package snakemake-executor-plugin-slurm).
#   snakemake -s workflow/Snakefile --profile workflow/profiles/slurm --config out=results/paper
# Set your partition and account below or with --default-resources.
slurm: true
jobs: 200                 # jobs queued at once
keep-going: true          # a failed test does not stop the others
rerun-incomplete: true    # a test whose job was killed runs again
latency-wait: 60          # shared file systems see a job's files late
printshellcmds: true
default-resources:
  - mem_mb=500             # a test of the paper peaks near 10 MB
  - runtime=60            # minutes per test (the paper's B tests: 5-7 on one core)
  # - slurm_partition=standard
  # - slurm_account=myproject
