#!/bin/bash
# One shard of an hstsim campaign per array task: task k of an array of N runs
#   hstsim batch --spec $CAMPAIGN --shard k/N --out $RESULTS/shard-k
# and a task that finds its shard directory already there (a retry after a time limit, a
# requeue) resumes it instead: nothing finished is run twice. hstsim stops cleanly on the
# SIGTERM Slurm sends at the time limit, keeping every finished row.
#
# Submit it with submit.sh (which also queues the merge), or by hand:
#   sbatch --array=0-3 --export=ALL,CAMPAIGN=/shared/campaign.json,RESULTS=/shared/results campaign-array.sbatch
# Environment: CAMPAIGN (a campaign file), RESULTS (a directory every node sees), HSTSIM (the
# binary; default: hstsim on PATH), HSTSIM_JOBS (worker threads; default: the task's CPUs).
# The task's log is Slurm's default (slurm-JOB_TASK.out) unless sbatch is given --output, as
# hstsim tune --slurm does (hstsim-shard-JOB_TASK.out, which it quotes when a task fails).
#SBATCH --job-name=hstsim-shard
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=2
set -euo pipefail
: "${CAMPAIGN:?set CAMPAIGN to the campaign file}" "${RESULTS:?set RESULTS to the results directory}"
: "${SLURM_ARRAY_TASK_ID:?submit this script as a job array (sbatch --array=0-N)}"
hstsim=${HSTSIM:-hstsim}
count=${SLURM_ARRAY_TASK_COUNT:?}
index=$((SLURM_ARRAY_TASK_ID - ${SLURM_ARRAY_TASK_MIN:-0}))  # --array=1-4 works as well as 0-3
jobs=${HSTSIM_JOBS:-${SLURM_CPUS_PER_TASK:-1}}
dir=$RESULTS/shard-$index
mkdir -p "$RESULTS"
if [ -f "$dir/campaign.json" ]; then
  exec "$hstsim" batch --quiet --resume "$dir" --jobs "$jobs"
fi
exec "$hstsim" batch --quiet --spec "$CAMPAIGN" --shard "$index/$count" --jobs "$jobs" --out "$dir"
