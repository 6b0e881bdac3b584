#!/usr/bin/env bash
# Every benchmark of the README's "Performance", in order (./dev.sh bench builds first). Timings
# are measured here, never asserted in tests; the figures are in tests/bench/RESULTS.md.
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
echo "== tests/bench/sessions_bench.py: 100 sessions at 1x, a viewer each; idle memory; create/delete cycles"
/usr/bin/python3 tests/bench/sessions_bench.py "$build" 100 10 1000
# The dashboard page in headless Chromium at 100x, all ten minutes of history on screen (the
# figure the e2e test prints as information only).
echo "== tests/bench/dashboard_rate.mjs: the dashboard at 100x holding 10 minutes of history"
if [ -d web/node_modules/playwright-core ] && [ -x "${HSTSIM_CHROMIUM:-/usr/bin/chromium}" ] && [ -d "$build/web" ]; then
  . tests/server/serve_helper.sh
  start_hstsim "$build/server/hstsim" --scenario paper-case2 --web-root "$build/web"
  node tests/bench/dashboard_rate.mjs "$HSTSIM_PORT" 10 600 || { stop_hstsim; exit 1; }
  stop_hstsim
else
  echo "skipped: needs web/node_modules (cd web && npm ci), Chromium (HSTSIM_CHROMIUM or /usr/bin/chromium) and $build/web"
fi
