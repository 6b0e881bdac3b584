#!/usr/bin/env bash
# A tune whose evaluations run as Slurm job arrays (`hstsim tune --slurm`) on a real single-node
# Slurm (docker/slurm/local-cluster.sh, as slurm_campaign_test.sh starts it): its tune.csv and
# tune.json's report must be byte-identical to the same tune run locally, every evaluation must
# have been an array of the asked shard count, and a task script that fails must end the tune
# with an error naming the Slurm job (not hang), keeping what was done; Ctrl-C cancels the job.
#   slurm_tune_test.sh HSTSIM_BINARY SOURCE_DIR
set -euo pipefail
hstsim=$(realpath "$1")
src=$(realpath "$2")
name=slurm_tune
logs=("*.err")
source "$src/tests/cluster/single_node_slurm.sh"

# Tiny: 6 samples of 5 s of paper-case2 (the fault start and motor drawn), r1 tuned, 4 evaluations.
cat > "$work/campaign.json" <<'JSON'
{
  "scenario": "paper-case2", "duration": 5, "samples": 6, "seed": 7, "worst": 2, "rank_by": "max_abs_e",
  "vary": [{"path": "faults[0].from", "dist": "uniform(1, 4)"},
           {"path": ["faults[0].motor", "faults[1].motor", "faults[2].motor"], "dist": "int(1, 16)"}]
}
JSON
tune=(tune --quiet --campaign "$work/campaign.json" --param 'controller.r1=log(0.5,2)' --objective max_abs_e
      --optimizer cobyla --budget 4 --validate-samples 3)

"$hstsim" "${tune[@]}" --jobs 2 --out "$work/local" 2> "$work/local.err" || fail "the local tune failed"
# One CPU per task, so that both shards of an evaluation run at once on a 2-core node.
"$hstsim" "${tune[@]}" --slurm "$src/docker/slurm/campaign-array.sbatch" --slurm-shards 2 --slurm-opt=--cpus-per-task=1 \
  --out "$work/slurm" 2> "$work/slurm.err" || fail "the tune on Slurm failed"
cmp "$work/local/tune.csv" "$work/slurm/tune.csv" || fail "tune.csv on Slurm differs from the local tune"
report() { /usr/bin/python3 -c 'import json, sys; print(json.dumps(json.load(open(sys.argv[1]))["report"], sort_keys=True))' "$1"; }
[ "$(report "$work/local/tune.json")" = "$(report "$work/slurm/tune.json")" ] || fail "tune.json's report on Slurm differs"
cmp "$work/local/tuned.scenario.json" "$work/slurm/tuned.scenario.json" || fail "tuned.scenario.json differs"
# Every evaluation and both validations were a 2-task array, each task a shard of its campaign.
for e in evaluation-0 evaluation-1 evaluation-2 evaluation-3 validation-start validation-best; do
  d=$work/slurm/slurm/$e
  for k in 0 1; do
    grep -q "\"count\": 2" "$d/shard-$k/campaign.json" 2>/dev/null || fail "$e: no shard $k/2 in $d"
  done
  [ ! -d "$d/shard-2" ] || fail "$e: a third shard"
  [ -f "$d/merged/results.csv" ] || fail "$e: no merged results.csv"
done

# A task script that fails: the first evaluation is an error naming the job, and the tune stops.
cat > "$work/failing.sbatch" <<'SH'
#!/bin/bash
echo "task $SLURM_ARRAY_TASK_ID: no hstsim on this node"
exit 3
SH
rc=0
timeout 120 "$hstsim" "${tune[@]}" --slurm "$work/failing.sbatch" --slurm-shards 2 --slurm-opt=--cpus-per-task=1 \
  --out "$work/failing" 2> "$work/failing.err" || rc=$?
[ $rc != 124 ] || fail "the tune with a failing task did not end within 120 s"
[ $rc = 1 ] || fail "the tune with a failing task exited $rc, not 1"
grep -Eq 'Slurm job [0-9]+ \(2 array tasks of .*failing.sbatch.*\) failed: sbatch --wait exited 3' "$work/failing.err" ||
  fail "the error does not name the failed job: $(cat "$work/failing.err")"
grep -q 'task 1: task 1: no hstsim on this node' "$work/failing.err" || fail "the error does not quote the task: $(cat "$work/failing.err")"
[ "$(wc -l < "$work/failing/tune.csv")" = 1 ] || fail "the failed evaluation reached tune.csv"
# Ctrl-C while an array runs: the job is cancelled and the tune stops as a stopped tune does (130).
printf '#!/bin/bash\nsleep 120\n' > "$work/slow.sbatch"
"$hstsim" "${tune[@]}" --slurm "$work/slow.sbatch" --slurm-shards 2 --slurm-opt=--cpus-per-task=1 --out "$work/stopped" \
  2> "$work/stopped.err" & pid=$!
running=""
for _ in $(seq 300); do
  running=$(squeue -h -t RUNNING -n slow.sbatch -o '%i' | head -1)
  [ -n "$running" ] && break
  sleep 0.1
done
[ -n "$running" ] || { kill "$pid"; fail "the slow array never ran"; }
kill -INT "$pid"
rc=0
wait "$pid" || rc=$?
[ $rc = 130 ] || fail "the tune stopped during an array exited $rc, not 130: $(cat "$work/stopped.err")"
left=""
for _ in $(seq 100); do
  left=$(squeue -h -n slow.sbatch -o '%i')
  [ -z "$left" ] && break
  sleep 0.1
done
[ -z "$left" ] || fail "the stopped tune left its job in the queue: $left"

echo "slurm_tune_test: 6 job arrays of 2 tasks; tune.csv, the report and tuned.scenario.json equal to a local tune; a failing task named: $(tail -n 1 "$work/failing.err")"
