#!/usr/bin/env bash
# hstsim's one entry point on a Debian bookworm machine: installs what a verb needs, builds, runs.
#   ./dev.sh serve [hstsim serve options]   the dashboard on the embedded default scenario
#   ./dev.sh test                           build and run every test (what CI runs)
#   ./dev.sh run [hstsim run options]       a headless run
#   ./dev.sh bench                          engine, snapshot and server benchmarks
#   ./dev.sh metrics-table                  the README's table: every preset, adaptive and baselines
#   ./dev.sh build [preset]                 release (default), debug, asan, tsan
set -euo pipefail
cd "$(dirname "$0")"
root=$(pwd)
export CCACHE_DIR=${CCACHE_DIR:-$root/build/.ccache}

# The dashboard's npm packages (web/package-lock.json), installed when missing or older than the
# lockfile; a no-op without a lockfile.
web_packages() {
  if [ -f web/package-lock.json ] && { [ ! -f web/node_modules/.package-lock.json ] ||
       [ web/package-lock.json -nt web/node_modules/.package-lock.json ]; }; then
    (cd web && npm ci --no-audit --no-fund --loglevel=error)
  fi
}

build() {
  local preset=${1:-release}
  web_packages
  cmake --preset "$preset" >/dev/null
  cmake --build --preset "$preset"
}

verb=${1:-help}
shift || true
case "$verb" in
  deps) .ci/deps "$@" ;;
  build)
    .ci/deps
    build "${1:-release}" ;;
  run)
    .ci/deps
    build release >/dev/null
    exec build/release/server/hstsim run "$@" ;;
  serve)
    .ci/deps
    build release
    exec build/release/server/hstsim serve "$@" ;;
  test)
    .ci/deps test
    build release
    ctest --preset release -j "$(nproc)" ;;
  bench)
    .ci/deps test bench
    build release
    tests/bench/run_benchmarks.sh ;;
  metrics-table)
    .ci/deps
    build release >/dev/null
    tests/bench/metrics_table.sh ;;
  *)
    sed -n '2,9p' "$0" | sed 's/^# \{0,1\}//'
    [ "$verb" = help ] || exit 2 ;;
esac
