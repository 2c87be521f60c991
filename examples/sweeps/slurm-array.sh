#!/bin/bash
# A sweep of 1600 runs as a Slurm job array of 16 shards, each on one node of the cluster.
#   mkdir -p sweeps/noise                          # Slurm writes the logs there
#   sbatch examples/sweeps/slurm-array.sh          # runs shards 1..16 (resubmit to resume)
#   esc sweep merge sweeps/noise/shard-*/ --out sweeps/noise   # once all have finished
# Every shard computes the same run list from the same arguments, so the shards need no
# coordination; a shard that is killed (time limit, preemption) resumes from its part file
# when the array task runs again (`scontrol requeue JOBID_K`, or a resubmission).
#
# Scaled by environment variables, which sbatch passes on to the tasks (defaults in brackets):
# ESC_SWEEP_SHARDS [16], ESC_SWEEP_SEEDS [1600], ESC_SWEEP_T_END [20], ESC_SWEEP_OUT
# [sweeps/noise], ESC, the esc binary [esc]; sbatch's flags override the #SBATCH lines, and
# --array must be 1-ESC_SWEEP_SHARDS:
#   ESC_SWEEP_SHARDS=4 ESC_SWEEP_SEEDS=400 ESC_SWEEP_OUT=small sbatch --array=1-4 \
#       --cpus-per-task=2 --output='small/slurm-%A_%a.out' examples/sweeps/slurm-array.sh
#SBATCH --job-name=esc-sweep
#SBATCH --array=1-16
#SBATCH --cpus-per-task=8
#SBATCH --time=02:00:00
#SBATCH --requeue
#SBATCH --output=sweeps/noise/slurm-%A_%a.out
set -euo pipefail
N=${ESC_SWEEP_SHARDS:-16}
K=${SLURM_ARRAY_TASK_ID}
OUT=${ESC_SWEEP_OUT:-sweeps/noise}
"${ESC:-esc}" sweep --preset noise-low --set "sim.t_end=${ESC_SWEEP_T_END:-20}" \
    --seeds "${ESC_SWEEP_SEEDS:-1600}" --threads "${SLURM_CPUS_PER_TASK}" \
    --shard "${K}/${N}" --out "${OUT}/shard-${K}"
