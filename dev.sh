#!/usr/bin/env bash
# hstsim's one entry point on a Debian bookworm machine: installs what a verb needs, builds, runs.
#   ./dev.sh serve [hstsim serve options]   the dashboard on the embedded default scenario
#   ./dev.sh test                           build and run every test (what CI runs)
#   ./dev.sh run [hstsim run options]       a headless run
#   ./dev.sh bench                          engine, snapshot and server benchmarks
#   ./dev.sh metrics-table                  the README's table: every preset, adaptive and baselines
#   ./dev.sh container [--cold]             build the container image with podman and check it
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

# build PRESET [TARGET...]: configure and build; only the named targets when given.
build() {
  local preset=${1:-release}
  shift || true
  web_packages
  cmake --preset "$preset" >/dev/null
  if [ $# -gt 0 ]; then
    cmake --build --preset "$preset" --target "$@"
  else
    cmake --build --preset "$preset"
  fi
}

# Where `serve` will listen, from its own --bind/--port/--base-path arguments (the server prints
# it again).
serve_address() {
  local bind=127.0.0.1 port=8080 base=/
  while [ $# -gt 0 ]; do
    case "$1" in
      --bind) bind=${2:-$bind}; shift ;;
      --bind=*) bind=${1#--bind=} ;;
      --port) port=${2:-$port}; shift ;;
      --port=*) port=${1#--port=} ;;
      --base-path) base=${2:-$base}; shift ;;
      --base-path=*) base=${1#--base-path=} ;;
    esac
    shift
  done
  echo "http://$bind:$port/${base#/}"
}

# The browser test's runtime and browser, printed before and after it runs: drift shows at once.
browser_versions() {
  echo "browser test: Node.js $(node --version 2>/dev/null || echo missing)," \
       "$( /usr/bin/chromium --version 2>/dev/null || echo 'no Chromium at /usr/bin/chromium')"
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
    # Only what serving needs: the binary and the dashboard's files, not the tests or benchmarks.
    echo "dev.sh serve: the dashboard will be on $(serve_address "$@") once hstsim is built"
    .ci/deps
    build release hstsim hstsim_web
    exec build/release/server/hstsim serve "$@" ;;
  test)
    .ci/deps test
    build release
    browser_versions
    rc=0
    ctest --preset release -j "$(nproc)" || rc=$?
    [ -f build/release/tests/web/versions.txt ] && echo "browser test used: $(cat build/release/tests/web/versions.txt)"
    exit $rc ;;
  bench)
    .ci/deps test bench
    build release
    tests/bench/run_benchmarks.sh ;;
  metrics-table)
    .ci/deps
    build release >/dev/null
    tests/bench/metrics_table.sh ;;
  container)
    # The host's binary is what the image's runs and snapshots are compared with.
    .ci/deps container
    build release hstsim hstsim_web
    exec docker/build_and_check.sh --hstsim build/release/server/hstsim "$@" ;;
  *)
    sed -n '2,9p' "$0" | sed 's/^# \{0,1\}//'
    [ "$verb" = help ] || exit 2 ;;
esac
