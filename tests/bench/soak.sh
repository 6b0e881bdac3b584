#!/usr/bin/env bash
# Soak: the server at max speed for SECONDS (default 600) with CLIENTS WebSocket clients (default
# 100) reading everything and a REST client injecting and repairing faults and changing gains
# once a second. Reports the clients' batches and disconnects, the REST answers that were not
# 2xx (there should be none: every command sent is valid), and the server's RSS over time.
#   BUILD=build/release tests/bench/soak.sh [seconds] [clients]
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${BUILD:-build/release}
seconds=${1:-600}
clients=${2:-100}
. tests/server/serve_helper.sh
start_hstsim "$build/server/hstsim"
trap 'stop_hstsim' EXIT
pid=$HSTSIM_PID
port=$HSTSIM_PORT
u=$HSTSIM_URL
log=$(mktemp)
H='Content-Type: application/json'
rss_mb() { awk '/VmRSS/ {printf "%.1f", $2 / 1024}' /proc/$pid/status; }
long=$(curl -s "$u/api/scenario" | /usr/bin/python3 -c 'import json,sys; s=json.load(sys.stdin); s["duration"]=9e6; print(json.dumps(s))')
curl -sf -H "$H" -d "$long" "$u/api/scenario" >/dev/null
curl -sf -H "$H" -d '{"factor":"max"}' "$u/api/speed" >/dev/null
curl -sf -H "$H" -d '{"action":"start"}' "$u/api/control" >/dev/null
echo "soak: $seconds s at max speed, $clients WebSocket clients, faults and gains every second; RSS at start $(rss_mb) MB"
"$build/tests/bench/ws_load" "$port" "$clients" "$seconds" >"$log.ws" 2>&1 &
ws=$!
bad=0 sent=0 motor=2 r2=2.0
rss=()
end=$(( $(date +%s) + seconds ))
next_rss=0
while [ "$(date +%s)" -lt "$end" ]; do
  code=$(curl -s -o "$log.body" -w '%{http_code}' -H "$H" -d "{\"motor\":$motor,\"force\":[{\"const\":150000}]}" "$u/api/faults")
  sent=$((sent + 1))
  if [ "$code" = 201 ]; then
    id=$(/usr/bin/python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["id"])' "$log.body")
  else
    bad=$((bad + 1)); echo "fault injection answered $code: $(cat "$log.body")"; id=""
  fi
  r2=$([ "$r2" = 2.0 ] && echo 2.5 || echo 2.0)
  code=$(curl -s -o "$log.body" -w '%{http_code}' -H "$H" -d "{\"r2\":$r2}" "$u/api/gains"); sent=$((sent + 1))
  [ "$code" = 200 ] || { bad=$((bad + 1)); echo "gains answered $code: $(cat "$log.body")"; }
  sleep 0.5
  if [ -n "$id" ]; then
    code=$(curl -s -o "$log.body" -w '%{http_code}' -X DELETE "$u/api/faults/$id"); sent=$((sent + 1))
    [ "$code" = 200 ] || { bad=$((bad + 1)); echo "repair answered $code: $(cat "$log.body")"; }
  fi
  motor=$(( motor % 15 + 2 ))
  sleep 0.5
  if [ "$(date +%s)" -ge "$next_rss" ]; then rss+=("$(rss_mb)"); next_rss=$(( $(date +%s) + 30 )); fi
done
wait $ws || true
t=$(curl -s "$u/api/state" | /usr/bin/python3 -c "import json,sys; s=json.load(sys.stdin); print(f\"{s['t']:.0f} s simulated, status {s['status']}\")")
echo "REST: $sent commands sent, $bad answered other than 2xx"
echo "WebSocket: $(cat "$log.ws")"
echo "simulation: $t"
echo "RSS every 30 s (MB): ${rss[*]}; at the end $(rss_mb) MB"
rm -f "$log" "$log.ws" "$log.body"
