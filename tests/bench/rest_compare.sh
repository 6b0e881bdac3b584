#!/usr/bin/env bash
# REST throughput against a yardstick: `hstsim serve` answering GET /api/state (the simulation
# running at 1x, so the state changes 50 times a second) and tests/bench/minimal_http_server
# (the same Beast build, one I/O thread, 1 KiB from memory), measured alternately in one run with
# wrk on the same machine. Prints each round, then the medians, the req/s ratio and the p99s.
#   BUILD=build/release tests/bench/rest_compare.sh [rounds=5] [seconds=10] [connections=32]
# WRK_THREADS (default 2): wrk's threads. With 2 on 2 cores, wrk and the server's I/O thread are
# three busy threads, and the p99 is the scheduler's (a 4 ms tick) more than the server's; 1
# leaves a core to each side, so it compares the servers. State which with the figures.
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${BUILD:-build/release}
rounds=${1:-5}
seconds=${2:-10}
conns=${3:-32}
wrk_threads=${WRK_THREADS:-2}
. tests/server/serve_helper.sh

minimal_log=$(mktemp)
"$build/tests/bench/minimal_http_server" 0 >"$minimal_log" &
minimal_pid=$!
start_hstsim "$build/server/hstsim"
trap 'kill -TERM $minimal_pid 2>/dev/null || true; wait $minimal_pid 2>/dev/null || true; rm -f "$minimal_log"; stop_hstsim' EXIT
for _ in $(seq 100); do grep -q "listening on" "$minimal_log" && break; sleep 0.05; done
minimal_url="http://127.0.0.1:$(sed -n 's/listening on //p' "$minimal_log")/"
curl -sf -H 'Content-Type: application/json' -d '{"action":"start"}' "$HSTSIM_URL/api/control" >/dev/null

echo "load before: $(cut -d' ' -f1-3 /proc/loadavg) (1, 5, 15 min); $(nproc) cores; wrk -t$wrk_threads -c$conns -d${seconds}s on the same cores"
echo "/api/state body: $(curl -s "$HSTSIM_URL/api/state" | wc -c) bytes; minimal body: $(curl -s "$minimal_url" | wc -c) bytes"

# One wrk run: prints "REQ_PER_S P50_MS P99_MS".
measure() {
  wrk -t"$wrk_threads" -c"$conns" -d"${seconds}s" --latency "$1" | awk '
    function ms(v) { if (v ~ /us$/) return v / 1000; if (v ~ /ms$/) return v + 0; if (v ~ /s$/) return v * 1000; return v }
    $1 == "50%" { p50 = ms($2) } $1 == "99%" { p99 = ms($2) } $1 == "Requests/sec:" { rps = $2 }
    /Non-2xx/ { bad = $NF } /Socket errors/ { err = $0 }
    END { if (bad != "") print "wrk: non-2xx answers: " bad > "/dev/stderr"; if (err != "") print "wrk: " err > "/dev/stderr";
          printf "%s %.3f %.3f\n", rps, p50, p99 }'
}

results=$(mktemp)
for i in $(seq "$rounds"); do
  read -r m_rps m_p50 m_p99 < <(measure "$minimal_url")
  read -r h_rps h_p50 h_p99 < <(measure "$HSTSIM_URL/api/state")
  echo "$m_rps $m_p99 $h_rps $h_p99" >>"$results"
  printf 'round %d: minimal %8.0f req/s p50 %.2f ms p99 %.2f ms | hstsim %8.0f req/s p50 %.2f ms p99 %.2f ms | ratio %.2f\n' \
    "$i" "$m_rps" "$m_p50" "$m_p99" "$h_rps" "$h_p50" "$h_p99" "$(awk -v a="$h_rps" -v b="$m_rps" 'BEGIN { print a / b }')"
done
/usr/bin/python3 - "$results" <<'EOF'
import statistics, sys
rows = [list(map(float, l.split())) for l in open(sys.argv[1])]
med = lambda k: statistics.median(r[k] for r in rows)
ratios = [r[2] / r[0] for r in rows]
print(f"median of {len(rows)} rounds: minimal {med(0):.0f} req/s (p99 {med(1):.2f} ms), "
      f"hstsim GET /api/state {med(2):.0f} req/s (p99 {med(3):.2f} ms); "
      f"ratio {statistics.median(ratios):.2f} (range {min(ratios):.2f}-{max(ratios):.2f})")
EOF
rm -f "$results"
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
