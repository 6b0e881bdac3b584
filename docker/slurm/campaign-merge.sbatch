#!/bin/bash
# The merge of an hstsim campaign's shards, queued with --dependency=afterok on the array so that
# it starts once every shard has finished: $RESULTS/shard-* -> $RESULTS/merged, the files the
# unsharded campaign writes (results.csv, summary.json, worst/, plots/, campaign.json).
# Environment: RESULTS, HSTSIM (as campaign-array.sbatch).
#SBATCH --job-name=hstsim-merge
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
#SBATCH --output=hstsim-merge-%j.out
set -euo pipefail
: "${RESULTS:?set RESULTS to the results directory}"
shopt -s nullglob
shards=("$RESULTS"/shard-*)
[ ${#shards[@]} -gt 0 ] || { echo "no shard directories in $RESULTS" >&2; exit 2; }
exec "${HSTSIM:-hstsim}" batch-merge "${shards[@]}" --out "$RESULTS/merged"
