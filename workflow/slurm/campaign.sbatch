#!/bin/bash
# A breccia campaign as a SLURM job array, without Snakemake (docs/cluster.md):
#   breccia plan --out DIR [--quick ...]
#   sbatch --array=0-$(( $(wc -l < DIR/tests.txt) - 1 )) workflow/slurm/campaign.sbatch DIR
#   breccia merge DIR        # when the array is done (or: sbatch --dependency=afterany:JOBID ...)
# Array task k runs line k+1 of DIR/tests.txt. A test already complete is
# skipped, so submitting the same array again runs only the missing ones.
# BRECCIA: the program (default: breccia on PATH); sbatch passes it on.
#SBATCH --job-name=breccia
#SBATCH --cpus-per-task=1
#SBATCH --mem=500M
#SBATCH --time=01:00:00
#SBATCH --output=breccia_%A_%a.out
set -euo pipefail
dir=${1:?usage: sbatch --array=0-N workflow/slurm/campaign.sbatch PLAN_DIR}
task=${SLURM_ARRAY_TASK_ID:?not an array task: submit with sbatch --array}
spec=$(sed -n "$((task + 1))p" "$dir/tests.txt")
if [ -z "$spec" ]; then
  echo "campaign.sbatch: $dir/tests.txt has no line $((task + 1)) (array index $task)" >&2
  exit 2
fi
exec "${BRECCIA:-breccia}" run --test "$dir/$spec" --threads "${SLURM_CPUS_PER_TASK:-1}"
