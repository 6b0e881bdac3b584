#!/usr/bin/env bash
# WebSocket fan-out against a real `hstsim serve` at 100x, loopback, the clients on the same
# cores: each client program on a server of its own (so that one storm does not follow another),
# the connect storm and the steady state reported apart (tests/bench/ws_load.cpp says how).
# ENCODING json (default) or binary: the stream the clients ask for (server/INTERFACES.md).
# The server's CPU per batch written (the whole run's CPU over the batches not dropped) depends
# less on the other load of the machine than the gaps do: it compares builds on a busy machine.
# Which side makes the long gaps: the server's tick interval and delivery histograms over the
# steady state (scraped when ws_load says it begins and ends; the Node client says neither), and
# the client's own lateness and the batches' wall-stamp gaps (ws_load prints them).
#   BUILD=build/release tests/bench/ws_fanout.sh [clients=500] [seconds=20] [beast|node|both=both] [json|binary=json]
# PIN=SERVER_CPUS:CLIENT_CPUS (taskset lists, e.g. PIN=0:1) pins every thread of the server and of
# the client to their own cores, a condition to state with the figures; SERVE_ARGS adds `hstsim
# serve` options (e.g. SERVE_ARGS="--threads 2").
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${BUILD:-build/release}
clients=${1:-500}
seconds=${2:-20}
which=${3:-both}
encoding=${4:-json}
case $encoding in json|binary) ;; *) echo "encoding: json or binary" >&2; exit 2 ;; esac
. tests/server/serve_helper.sh

one() {
  local name=$1
  shift
  # shellcheck disable=SC2086 # SERVE_ARGS is a list of options
  start_hstsim "$build/server/hstsim" ${SERVE_ARGS:-}
  trap 'stop_hstsim' EXIT
  local u=$HSTSIM_URL pid=$HSTSIM_PID
  local pin_client=()
  if [ -n "${PIN:-}" ]; then
    taskset -a -p -c "${PIN%%:*}" "$pid" >/dev/null
    pin_client=(taskset -c "${PIN#*:}")
  fi
  local H='Content-Type: application/json'
  metric() { curl -s "$u/metrics" | awk -v m="$1" '$1 == m {print $2}'; }
  local long
  long=$(curl -s "$u/api/scenario" | /usr/bin/python3 -c 'import json,sys; s=json.load(sys.stdin); s["duration"]=1e6; print(json.dumps(s))')
  curl -sf -H "$H" -d "$long" "$u/api/scenario" >/dev/null
  curl -sf -H "$H" -d '{"factor":100}' "$u/api/speed" >/dev/null
  curl -sf -H "$H" -d '{"action":"start"}' "$u/api/control" >/dev/null
  sleep 2  # the history the clients get is then a few minutes of the run, as a late viewer's
  local d0 c0 w0 c1 w1 d1 hz
  d0=$(metric hstsim_ws_batches_dropped_total); s0=$(metric hstsim_ws_batches_sent_total)
  c0=$(awk '{print $14 + $15}' /proc/$pid/stat); w0=$(date +%s.%N)
  echo "== $name: $clients clients, simulation at 100x, $encoding stream${PIN:+, server on CPUs ${PIN%%:*} and client on ${PIN#*:}}${SERVE_ARGS:+, serve $SERVE_ARGS}"
  local scrapes
  scrapes=$(mktemp -d)
  # The scrapes at ws_load's marks bound the histograms to its steady state.
  "${pin_client[@]}" "$@" "$HSTSIM_PORT" "$clients" "$seconds" 30 30 "$encoding" | while IFS= read -r line; do
    case $line in
      "steady state begins")
        cat /proc/$pid/stat /proc/$pid/task/*/status >"$scrapes/begin.proc"
        curl -s "$u/metrics" >"$scrapes/begin" ;;
      "steady state ends")
        cat /proc/$pid/stat /proc/$pid/task/*/status >"$scrapes/end.proc"
        curl -s "$u/metrics" >"$scrapes/end" ;;
      *) echo "$line" ;;
    esac
  done || echo "  (some clients failed)"
  if [ -s "$scrapes/begin" ] && [ -s "$scrapes/end" ]; then
    echo "  server, steady state (its /metrics and /proc):"
    /usr/bin/python3 - "$scrapes" "$(getconf CLK_TCK)" <<'PY'
import sys
d, hz = sys.argv[1], int(sys.argv[2])
def proc(name):
    lines = open(f"{d}/{name}.proc").read().splitlines()
    f = lines[0].rsplit(")", 1)[1].split()  # fields from the 3rd on
    ctx = sum(int(l.split()[1]) for l in lines if l.startswith(("voluntary_ctxt_switches", "nonvoluntary_ctxt_switches")))
    return int(f[11]), int(f[12]), ctx
def metric(name, m):
    for line in open(f"{d}/{name}"):
        if line.startswith(m + " "):
            return float(line.split()[1])
    return 0.0
(u0, s0, c0), (u1, s1, c1) = proc("begin"), proc("end")
w = sum(metric("end", m) - metric("begin", m) for m in ["hstsim_ws_batches_sent_total"]) - \
    (metric("end", "hstsim_ws_batches_dropped_total") - metric("begin", "hstsim_ws_batches_dropped_total"))
w = max(w, 1)
print(f"  CPU per batch written {1e6 * (u1 - u0 + s1 - s0) / hz / w:.1f} us (user {1e6 * (u1 - u0) / hz / w:.1f}, "
      f"system {1e6 * (s1 - s0) / hz / w:.1f}; {int(w)} batches), context switches of its threads {c1 - c0}")
PY
    /usr/bin/python3 tests/bench/histogram_window.py "$scrapes/begin" "$scrapes/end" 0.05 \
      hstsim_ws_tick_interval_seconds hstsim_ws_tick_delivery_seconds
  fi
  rm -rf "$scrapes"
  c1=$(awk '{print $14 + $15}' /proc/$pid/stat); w1=$(date +%s.%N)
  d1=$(metric hstsim_ws_batches_dropped_total); s1=$(metric hstsim_ws_batches_sent_total)
  hz=$(getconf CLK_TCK)
  /usr/bin/python3 -c "print(f'  server: CPU {100*($c1-$c0)/$hz/($w1-$w0):.0f} % of one core over the whole run (2 cores = 200 %), realtime factor {float(\"$(metric hstsim_realtime_factor)\"):.1f}, batches dropped for slow clients {int(float(\"$d1\") - float(\"$d0\"))} (storm and steady state), load average {open(\"/proc/loadavg\").read().split()[0]}'); w = (float(\"$s1\") - float(\"$s0\")) - (float(\"$d1\") - float(\"$d0\")); print(f'  server CPU per batch written {1e6*($c1-$c0)/$hz/max(w, 1):.1f} us (the simulation included; {int(w)} batches)')"
  stop_hstsim
  trap - EXIT
}

case $which in
  beast|both) one "ws_load (Beast client, 2 threads)" "$build/tests/bench/ws_load" ;;&
  node|both) one "ws_load_node.mjs (npm ws client, 1 thread)" node tests/bench/ws_load_node.mjs ;;
  beast|node|both) ;;
  *) echo "usage: ws_fanout.sh [clients] [seconds] [beast|node|both] [json|binary]" >&2; exit 2 ;;
esac
