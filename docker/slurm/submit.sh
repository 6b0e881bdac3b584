#!/bin/bash
# Queues an hstsim campaign on Slurm: an array of SHARDS tasks (one shard each) and the merge,
# which waits for all of them (--dependency=afterok). Prints the two job ids.
#   docker/slurm/submit.sh CAMPAIGN.json RESULTS_DIR [SHARDS] [extra sbatch options...]
# RESULTS_DIR must be visible from every node (a shared file system). HSTSIM may name the binary.
set -euo pipefail
if [ $# -lt 2 ]; then
  sed -n '2,5p' "$0" | sed 's/^# \{0,1\}//' >&2
  exit 2
fi
here=$(cd "$(dirname "$0")" && pwd)
campaign=$(realpath "$1")
results=$(realpath -m "$2")
shards=${3:-4}
shift $(( $# >= 3 ? 3 : 2 ))
[ -f "$campaign" ] || { echo "submit.sh: no campaign file $campaign" >&2; exit 2; }
mkdir -p "$results"
env=ALL,CAMPAIGN=$campaign,RESULTS=$results${HSTSIM:+,HSTSIM=$HSTSIM}
array=$(sbatch --parsable --array=0-$((shards - 1)) --chdir="$results" --export="$env" "$@" "$here/campaign-array.sbatch")
array=${array%%;*}
merge=$(sbatch --parsable --dependency=afterok:"$array" --kill-on-invalid-dep=yes --chdir="$results" --export="$env" "$@" \
        "$here/campaign-merge.sbatch")
merge=${merge%%;*}
echo "array $array"
echo "merge $merge"
