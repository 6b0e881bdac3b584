#!/usr/bin/env bash
# WebSocket fan-out against a real `hstsim serve` at 100x, loopback, the clients on the same
# cores: each client program on a server of its own (so that one storm does not follow another),
# the connect storm and the steady state reported apart (tests/bench/ws_load.cpp says how).
# ENCODING json (default) or binary: the stream the clients ask for (server/INTERFACES.md).
# The server's CPU per batch written (the whole run's CPU over the batches not dropped) depends
# less on the other load of the machine than the gaps do: it compares builds on a busy machine.
#   BUILD=build/release tests/bench/ws_fanout.sh [clients=500] [seconds=20] [beast|node|both=both] [json|binary=json]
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
  start_hstsim "$build/server/hstsim"
  trap 'stop_hstsim' EXIT
  local u=$HSTSIM_URL pid=$HSTSIM_PID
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
  echo "== $name: $clients clients, simulation at 100x, $encoding stream"
  "$@" "$HSTSIM_PORT" "$clients" "$seconds" 30 30 "$encoding" || echo "  (some clients failed)"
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
