#!/usr/bin/env bash
# Every benchmark of the README, in order (./dev.sh bench builds first). Timings are measured
# here, never asserted in tests.
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${BUILD:-build/release}
echo "== engine: steps per second (Google Benchmark)"
"$build/tests/bench/engine_bench" --benchmark_counters_tabular=true
echo "== campaigns: 1,000 samples of 100 s, jobs 1 and 2 against the single runs"
"$build/tests/bench/campaign_bench"
for extra in tests/bench/render_compare.sh tests/bench/rest_compare.sh tests/bench/server_load.sh tests/bench/ws_fanout.sh; do
  if [ -x "$extra" ]; then
    echo "== $extra"
    BUILD=$build "$extra"
  fi
done
