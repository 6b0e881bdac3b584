#!/usr/bin/env bash
# Server benchmarks, loopback only and bounded in time (~2 min): pacing at 1x, speed at max
# against the headless engine, WebSocket fan-out with ws_load (REST throughput: rest_compare.sh;
# the fan-out alone, with 500 clients and the Node cross-check: ws_fanout.sh).
#   BUILD=build/release tests/bench/server_load.sh [clients=200] [seconds=20]
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${BUILD:-build/release}
bin=$build/server/hstsim
clients=${1:-200}
seconds=${2:-20}
. tests/server/serve_helper.sh
start_hstsim "$bin"
trap 'stop_hstsim' EXIT
pid=$HSTSIM_PID
port=$HSTSIM_PORT
u=$HSTSIM_URL
H='Content-Type: application/json'
post() { curl -sf -H "$H" -d "$2" "$u$1" >/dev/null; }
metric() { curl -s "$u/metrics" | awk -v m="$1" '$1 == m {print $2}'; }
state_t() { curl -s "$u/api/state" | /usr/bin/python3 -c 'import json,sys; print(json.load(sys.stdin)["t"])'; }
cpu_ticks() { awk '{print $14 + $15}' /proc/$pid/stat; }
rss_mb() { awk '/VmRSS/ {printf "%.1f", $2 / 1024}' /proc/$pid/status; }
# A long scenario, so that no phase runs out of simulated time.
long=$(curl -s "$u/api/scenario" | /usr/bin/python3 -c 'import json,sys; s=json.load(sys.stdin); s["duration"]=1e6; print(json.dumps(s))')
post /api/scenario "$long"
echo "server pid $pid on port $port, RSS $(rss_mb) MB"

echo "== pacing at 1x over 30 s"
post /api/control '{"action":"start"}'
sleep 1
s0=$(state_t); w0=$(date +%s.%N)
sleep 30
s1=$(state_t); w1=$(date +%s.%N)
/usr/bin/python3 -c "s=($s1-$s0); w=($w1-$w0); print(f'simulated {s:.3f} s in {w:.3f} s of wall time: ratio {s/w:.5f} (error {abs(s/w-1)*100:.3f} %)')"
echo "pacing error p99: $(/usr/bin/python3 -c "print(f'{1000 * $(metric hstsim_pacing_error_p99_seconds):.3f}')") ms (|target - simulated| in wall ms, sampled every burst)"

echo "== max speed against the headless engine, three alternating pairs (this VM's speed drifts)"
# Two ratios. Per wall second: what a user sees, but on a loaded machine it measures how much of
# a core the simulation gets. Per CPU second of the simulation threads (the hstsim-sim pool: one
# session's slices run on whichever worker is free, so their times are summed), set against the
# engine benchmark's steps per CPU second: what the history, the monitor and the runner cost,
# whatever else runs on the machine.
sim_ticks() {
  local f total=0
  for f in $(grep -lx hstsim-sim /proc/"$pid"/task/*/comm); do
    total=$((total + $(awk '{print $14 + $15}' "${f%/comm}/stat")))
  done
  echo "$total"
}
hz=$(getconf CLK_TCK)
post /api/speed '{"factor":"max"}'
sleep 1
ratios=()
cpu_ratios=()
for _ in 1 2 3; do
  st0=$(metric hstsim_sim_steps_total); w0=$(date +%s.%N); c0=$(sim_ticks)
  sleep 3
  st1=$(metric hstsim_sim_steps_total); w1=$(date +%s.%N); c1=$(sim_ticks)
  post /api/control '{"action":"pause"}'
  engine=$("$build/tests/bench/engine_bench" --benchmark_filter='paper_case2' --benchmark_min_time=1 --benchmark_format=json 2>/dev/null |
    /usr/bin/python3 -c 'import json,sys; print(json.load(sys.stdin)["benchmarks"][0]["steps_per_s"])')
  post /api/control '{"action":"start"}'
  r=$(/usr/bin/python3 -c "print(($st1-$st0)/($w1-$w0))")
  rc=$(/usr/bin/python3 -c "print(($st1-$st0)/(($c1-$c0)/$hz))")
  ratios+=("$(/usr/bin/python3 -c "print(f'{100*$r/$engine:.0f}')")")
  cpu_ratios+=("$(/usr/bin/python3 -c "print(f'{100*$rc/$engine:.0f}')")")
  /usr/bin/python3 -c "print(f'  server {$r/1e6:.2f} M steps per wall s, {$rc/1e6:.2f} M per CPU s of the hstsim-sim pool; headless engine {$engine/1e6:.2f} M steps per CPU s: {100*$r/$engine:.0f} % / {100*$rc/$engine:.0f} %')"
done
echo "  median: $(printf '%s\n' "${ratios[@]}" | sort -n | sed -n 2p) % of the engine per wall second, $(printf '%s\n' "${cpu_ratios[@]}" | sort -n | sed -n 2p) % per CPU second"
post /api/control '{"action":"pause"}'

echo "== WebSocket fan-out: $clients clients for $seconds s, simulation at 100x"
post /api/speed '{"factor":100}'
post /api/control '{"action":"start"}'
c0=$(cpu_ticks); w0=$(date +%s.%N)
"$build/tests/bench/ws_load" "$port" "$clients" "$seconds"
c1=$(cpu_ticks); w1=$(date +%s.%N)
hz=$(getconf CLK_TCK)
/usr/bin/python3 -c "print(f'server CPU {100*($c1-$c0)/$hz/($w1-$w0):.0f} % of one core (2 cores = 200 %), RSS {$(rss_mb)} MB, realtime factor {float(\"$(metric hstsim_realtime_factor)\"):.1f}, dropped batches $(metric hstsim_ws_batches_dropped_total)')"

echo "== slowloris: slowhttptest, 400 connections trickling headers for 20 s, while normal requests go on"
post /api/control '{"action":"pause"}'
slowlog=$(mktemp)
slowhttptest -c 400 -H -i 5 -r 100 -t GET -u "$u/api/state" -x 24 -p 3 -l 20 2>&1 | sed 's/\x1b\[[0-9;]*m//g' >"$slowlog" &
slow=$!
worst=0
for _ in $(seq 10); do
  sleep 2
  t=$(curl -s -o /dev/null -w '%{time_total}' "$u/api/state")
  worst=$(/usr/bin/python3 -c "print(max($worst, $t))")
done
wait $slow || true
echo "  slowhttptest: $(grep -m1 'service available' "$slowlog" | tr -s ' ') / $(grep -m1 'Exit status' "$slowlog" | tr -s ' ')"
echo "  normal GET /api/state meanwhile: slowest of 10 took $(/usr/bin/python3 -c "print(f'{1000*$worst:.1f}')") ms"
rm -f "$slowlog"
