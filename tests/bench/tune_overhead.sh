#!/bin/sh
# Evaluations per second of `hstsim tune` against the throughput of the campaign it evaluates:
# K campaigns run by `hstsim batch` one after another, then a tune of budget K on the same
# campaign (same samples, duration, jobs), alternately ROUNDS times. Prints per round the mean
# wall time of one campaign under batch (which also writes summary.json, worst/ and plots) and of
# one evaluation in the tune (tune.json's tuning_wall_s / evaluations: the optimizer's
# evaluations alone, without the validation and nominal runs).
#
#   tests/bench/tune_overhead.sh [HSTSIM] [SAMPLES] [DURATION] [K] [JOBS] [ROUNDS]
set -eu
HSTSIM=${1:-build/release/server/hstsim}
SAMPLES=${2:-8}
DURATION=${3:-2000}
K=${4:-6}
JOBS=${5:-2}
ROUNDS=${6:-2}
CAMPAIGN=$(dirname "$0")/../../assets/campaigns/paper-case2-faults.json
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
now() { date +%s.%N; }
r=0
while [ "$r" -lt "$ROUNDS" ]; do
  t0=$(now)
  k=0
  while [ "$k" -lt "$K" ]; do
    "$HSTSIM" batch --spec "$CAMPAIGN" --samples "$SAMPLES" --duration "$DURATION" --jobs "$JOBS" --quiet \
      --out "$WORK/batch-$r-$k" 2>/dev/null || true
    k=$((k + 1))
  done
  t1=$(now)
  "$HSTSIM" tune --campaign "$CAMPAIGN" --param 'controller.r1=log(0.2,5)' --param 'controller.r2=log(0.4,10)' \
    --samples "$SAMPLES" --duration "$DURATION" --budget "$K" --validate-samples 1 --jobs "$JOBS" --quiet \
    --out "$WORK/tune-$r" 2>/dev/null
  /usr/bin/python3 - "$WORK/tune-$r/tune.json" "$t0" "$t1" "$K" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
batch = (float(sys.argv[3]) - float(sys.argv[2])) / int(sys.argv[4])
tune = j["tuning_wall_s"] / j["evaluations"]
print(f"campaign under batch {batch:.3f} s, evaluation in tune {tune:.3f} s, tune/batch {tune / batch:.3f}")
PY
  r=$((r + 1))
done
