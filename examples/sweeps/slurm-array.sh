#!/bin/bash
# A sweep of 1600 runs as a Slurm job array of 16 shards, each on one node of the cluster.
#   sbatch examples/sweeps/slurm-array.sh          # runs shards 1..16 (resubmit to resume)
#   esc sweep merge sweeps/noise/shard-*/ --out sweeps/noise   # once all have finished
# Every shard computes the same run list from the same arguments, so the shards need no
# coordination; a shard that is killed (time limit, preemption) resumes from its part file
# when the array task runs again.
#SBATCH --job-name=esc-sweep
#SBATCH --array=1-16
#SBATCH --cpus-per-task=8
#SBATCH --time=02:00:00
#SBATCH --requeue
#SBATCH --output=sweeps/noise/slurm-%A_%a.out
set -euo pipefail
N=16
K=${SLURM_ARRAY_TASK_ID}
esc sweep --preset noise-low --set sim.t_end=20 --seeds 1600 \
    --threads "${SLURM_CPUS_PER_TASK}" \
    --shard "${K}/${N}" --out "sweeps/noise/shard-${K}"
