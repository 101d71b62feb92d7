#!/bin/bash
# A chauffeur sweep as a Slurm job array: array task I runs shard I/N of the grid into its own
# folder; `chauffeur sweep merge` joins them afterwards (see README.md beside this file).
#
#   sbatch --export=ALL,SWEEP=scenarios/sweeps/robustness.toml,OUT=$PWD/sweep-out deploy/slurm/sweep.sbatch
#
# N is the array's size: change `--array=0-15` (16 shards) and nothing else. The array must
# start at 0 and step by 1, since shards are numbered 0 to N-1 (checked below).
#SBATCH --job-name=chauffeur-sweep
#SBATCH --array=0-15
#SBATCH --cpus-per-task=2
#SBATCH --time=04:00:00
#SBATCH --output=chauffeur-sweep-%A_%a.log
set -euo pipefail

: "${SWEEP:?set SWEEP to the sweep file}"
: "${OUT:?set OUT to the folder that receives one sub-folder per shard}"
if [ "${SLURM_ARRAY_TASK_MIN}" != 0 ] || [ "${SLURM_ARRAY_TASK_COUNT}" != $((SLURM_ARRAY_TASK_MAX + 1)) ]; then
    echo "chauffeur-sweep: the array must be 0-(N-1) with step 1, got ${SLURM_ARRAY_TASK_MIN}-${SLURM_ARRAY_TASK_MAX} (${SLURM_ARRAY_TASK_COUNT} tasks)" >&2
    exit 2
fi
SHARDS=$((SLURM_ARRAY_TASK_MAX + 1))

# A requeued task reruns into the same folder and goes on where it stopped.
exec chauffeur sweep run "${SWEEP}" \
    --jobs "${SLURM_CPUS_PER_TASK:-1}" \
    --shard "${SLURM_ARRAY_TASK_ID}/${SHARDS}" \
    --out "${OUT}/shard-${SLURM_ARRAY_TASK_ID}"
