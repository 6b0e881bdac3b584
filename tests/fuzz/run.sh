#!/usr/bin/env bash
# Runs every fuzz target for SECONDS (default 60) from its committed seed corpus, with a working
# corpus in the build directory so that CI starts from the seeds each time.
#   tests/fuzz/run.sh [seconds] [build dir]       (long runs: tests/fuzz/run.sh 3600)
set -euo pipefail
cd "$(dirname "$0")/../.."
seconds=${1:-60}
build=${2:-build/fuzz}
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/tests/lsan.supp}
status=0
for target in scenario_codec ws_command http_request; do
  work="$build/corpus/$target"
  mkdir -p "$work"
  echo "== fuzz $target for ${seconds} s"
  "$build/tests/fuzz/${target}_fuzz" -max_total_time="$seconds" -max_len=65536 -timeout=10 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$build/crash-$target-" "$work" "tests/fuzz/corpus/$target" 2>&1 |
    grep -E "^(#[0-9]+ +DONE|stat::number_of_executed_units|stat::peak_rss_mb|==[0-9]+==ERROR|SUMMARY|Done|INFO: seed corpus)" || true
  if ls "$build"/crash-"$target"-* >/dev/null 2>&1; then
    echo "fuzz $target: crash artifacts in $build" >&2
    status=1
  fi
done
exit $status
