#!/usr/bin/env bash
# A campaign on a real Slurm cluster: a single node on this machine (docker/slurm/local-cluster.sh:
# Debian's slurm-wlm and munge, private ports, everything in a temporary directory), the
# campaign submitted as a 4-task job array plus the merge job with --dependency=afterok
# (docker/slurm/submit.sh), and the merged files compared byte for byte with a local run. The
# daemons are stopped by their pid files whatever happens.
#   slurm_campaign_test.sh HSTSIM_BINARY SOURCE_DIR
set -euo pipefail
hstsim=$(realpath "$1")
src=$(realpath "$2")
name=slurm_campaign
logs=("results/*.out")
source "$src/tests/cluster/single_node_slurm.sh"

# Small: 16 samples of 10 s of paper-case2 (the fault start and the initial offset drawn).
cat > "$work/campaign.json" <<'JSON'
{
  "scenario": "paper-case2", "duration": 10, "samples": 16, "seed": 4, "rank_by": "max_abs_e", "worst": 3,
  "vary": [{"path": "faults[0].from", "dist": "uniform(1, 9)"},
           {"path": ["faults[0].motor", "faults[1].motor", "faults[2].motor"], "dist": "int(1, 16)"},
           {"path": "initial.x", "dist": "uniform(-1, 0)"}]
}
JSON

# One CPU per task: two of the four tasks run at once on a 2-core machine.
ids=$(HSTSIM=$hstsim HSTSIM_JOBS=1 "$src/docker/slurm/submit.sh" "$work/campaign.json" "$work/results" 4 --cpus-per-task=1)
array=$(awk '$1 == "array" {print $2}' <<<"$ids")
merge=$(awk '$1 == "merge" {print $2}' <<<"$ids")
[ -n "$array" ] && [ -n "$merge" ] || fail "submit.sh printed no job ids: $ids"
# The array really is four tasks, and the merge waits for it.
tasks=$(squeue -h -r -j "$array" -o '%i' | wc -l)
dep=$(scontrol show job "$merge" | grep -o 'Dependency=[^ ]*')
echo "array $array ($tasks tasks queued or running), merge $merge ($dep)"
# (Once the array has finished, Slurm clears the dependency and shows "(null)".)
[[ "$dep" == *"afterok:${array}"* || "$dep" == "Dependency=(null)" ]] || fail "the merge job does not depend on the array: $dep"

state() { scontrol show job "$1" 2>/dev/null | grep -o 'JobState=[A-Z_]*' | head -1 | cut -d= -f2; }
for _ in $(seq 1200); do
  s=$(state "$merge")
  case "$s" in COMPLETED|FAILED|CANCELLED|TIMEOUT|NODE_FAIL|OUT_OF_MEMORY) break ;; esac
  sleep 0.1
done
[ "$s" = COMPLETED ] || fail "the merge job ended $s"
for k in 0 1 2 3; do
  t=$(scontrol show job "${array}_$k" 2>/dev/null | grep -o 'JobState=[A-Z_]*' | head -1)
  [ "$t" = JobState=COMPLETED ] || fail "array task $k: $t"
  [ -f "$work/results/shard-$k/results.csv" ] || fail "no results.csv for shard $k"
done

"$hstsim" batch --quiet --spec "$work/campaign.json" --out "$work/local" || fail "the local run failed"
for f in results.csv summary.json campaign.json; do
  cmp "$work/local/$f" "$work/results/merged/$f" || fail "$f of the Slurm run differs from the local run"
done
rows=$(($(wc -l < "$work/results/merged/results.csv") - 1))
[ "$rows" = 16 ] || fail "the merged table has $rows rows, not 16"
echo "slurm_campaign_test: 4 array tasks and the merge on Slurm; results.csv, summary.json and campaign.json equal to a local run"
