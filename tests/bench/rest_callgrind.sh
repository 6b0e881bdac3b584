#!/usr/bin/env bash
# Instructions (callgrind's Ir, user space) and allocations (calls of malloc) per GET /api/state on each busy thread of
# `hstsim serve`: counts, not times, so builds compare on a loaded machine. The server runs under
# callgrind (one thread at a time, so few requests per publication); wrk drives it for S seconds;
# the counters are zeroed before and dumped after wrk's run. PAUSED=1: the simulation paused
# (no publications: the request path alone); otherwise running at 1x.
#   BUILD=build/release tests/bench/rest_callgrind.sh [seconds=8]
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${BUILD:-build/release}
secs=${1:-8}
out=$(mktemp -d)
log=$out/log
valgrind --tool=callgrind --separate-threads=yes --callgrind-out-file="$out/cg.%p" "$build/server/hstsim" serve --port 0 >"$log" 2>&1 &
pid=$!
trap 'kill -TERM $pid 2>/dev/null || true; wait $pid 2>/dev/null || true; rm -rf "$out"' EXIT
for _ in $(seq 600); do grep -q "http://127.0.0.1:" "$log" && break; sleep 0.1; done
url=http://127.0.0.1:$(sed -n 's|.*http://127.0.0.1:\([0-9]*\)/.*|\1|p' "$log" | head -1)
[ -n "${PAUSED:-}" ] || curl -sf -H 'Content-Type: application/json' -d '{"action":"start"}' "$url/api/control" >/dev/null
sleep 1
callgrind_control -z $pid >/dev/null 2>&1
wrk -t2 -c32 -d"${secs}s" "$url/api/state" >"$out/wrk"
callgrind_control -d $pid >/dev/null 2>&1
req=$(awk '/requests in/ {print $1}' "$out/wrk")
echo "$req requests in ${secs} s ($( [ -n "${PAUSED:-}" ] && echo paused || echo 1x)); load $(cut -d' ' -f1-3 /proc/loadavg)"
for f in "$out"/cg.*.1-*; do
  ir=$(awk '/^summary:|^totals:/ {print $2; exit}' "$f")
  [ "${ir:-0}" -gt 1000000 ] || continue
  tree=$(callgrind_annotate --inclusive=yes --tree=calling "$f" 2>/dev/null)
  if grep -q "HttpSession::handle" <<<"$tree"; then name="I/O thread"
  elif grep -q "SimRunner::run_slice" <<<"$tree"; then name="simulation worker"
  else continue; fi
  made=$(grep -E '> +\?\?\?:hstsim::http::StateCache::serialize' <<<"$tree" | grep -oE '\([0-9,]+x\)' | head -1 || true)
  # Every allocation is a call of malloc (operator new's included): the calls from all callers.
  mallocs=$(grep -E '>\s+\S*:malloc \(' <<<"$tree" | grep -oE '\([0-9,]+x\)' | tr -d '(),x' | awk '{s += $1} END {print s + 0}')
  echo "$name: $((ir / req)) Ir per request; mallocs per request: $(awk -v m="$mallocs" -v r="$req" 'BEGIN {printf "%.2f", m / r}'); state bodies serialized on it: ${made:-(0x)}"
done
