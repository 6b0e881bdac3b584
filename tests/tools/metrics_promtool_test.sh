#!/usr/bin/env bash
# /metrics as Prometheus' own tools see it, against a real `hstsim serve --token` on a free port:
#  1. `promtool check metrics` accepts the scrape, and rejects it once a counter is re-typed as the
#     gauge it used to be (so the lint really runs over our series);
#  2. the counters move when commands are sent over REST;
#  3. docker/prometheus/prometheus.yml (only the target changed) passes `promtool check config`,
#     and a real Prometheus started with it scrapes the server with the bearer token: target up.
#   metrics_promtool_test.sh HSTSIM SOURCE_DIR
set -u
bin=$1
src=$2
for tool in promtool prometheus curl; do
  command -v "$tool" >/dev/null || { echo "FAIL: $tool is missing (Debian package prometheus / curl, .ci/apt-packages [test])"; exit 1; }
done
. "$src/tests/server/serve_helper.sh"
tmp=$(mktemp -d)
prom_pid=
token=metrics-test-token
cleanup() {
  [ -n "$prom_pid" ] && kill -TERM "$prom_pid" 2>/dev/null && wait "$prom_pid" 2>/dev/null
  [ -n "${HSTSIM_PID:-}" ] && stop_hstsim
  rm -rf "$tmp"
}
trap cleanup EXIT
fail() { echo "FAIL: $*"; exit 1; }

start_hstsim "$bin" --token "$token" || exit 1
scrape() { curl -sf "$HSTSIM_URL/metrics" || fail "GET /metrics failed"; }
value() { awk -v n="$1" '$1 == n { print $2 }' "$2"; }
post() { curl -sf -o /dev/null -H "Authorization: Bearer $token" -H 'Content-Type: application/json' -X POST -d "$2" "$HSTSIM_URL$1"; }

# 1. The lint, and that it would catch the old typing.
scrape >"$tmp/before.txt"
promtool check metrics <"$tmp/before.txt" || fail "promtool check metrics rejects /metrics (above)"
echo "ok: promtool check metrics accepts $(grep -c '^# TYPE' "$tmp/before.txt") families"
sed 's/^# TYPE hstsim_sim_steps_total counter$/# TYPE hstsim_sim_steps_total gauge/' "$tmp/before.txt" >"$tmp/retyped.txt"
cmp -s "$tmp/before.txt" "$tmp/retyped.txt" && fail "hstsim_sim_steps_total is not a counter in the scrape"
promtool check metrics <"$tmp/retyped.txt" >/dev/null 2>&1 && fail "promtool accepted a gauge named _total: the lint did not run"
echo "ok: the same scrape with steps typed as a gauge is rejected"
for name in hstsim_sim_steps_total hstsim_commands_total hstsim_commands_refused_total hstsim_command_queue_full_total \
            hstsim_pacing_resyncs_total hstsim_ws_batches_sent_total; do
  grep -qx "# TYPE $name counter" "$tmp/before.txt" || fail "$name is not typed counter"
done
grep -qx "# TYPE hstsim_pacing_error_p99_seconds gauge" "$tmp/before.txt" || fail "hstsim_pacing_error_p99_seconds missing"
grep -q milliseconds "$tmp/before.txt" && fail "a series is still in milliseconds"

# 2. Counters move with commands: two applied steps, one refused repair (no such fault).
post /api/control '{"action":"step","steps":250}' || fail "POST step"
post /api/control '{"action":"step","steps":250}' || fail "POST step"
code=$(curl -s -o /dev/null -w '%{http_code}' -H "Authorization: Bearer $token" -X DELETE "$HSTSIM_URL/api/faults/987654")
[ "$code" = 404 ] || fail "DELETE of an unknown fault answered $code, expected 404"
scrape >"$tmp/after.txt"
promtool check metrics <"$tmp/after.txt" || fail "promtool check metrics rejects /metrics after commands"
moved() {  # NAME DELTA: the counter grew by exactly DELTA
  local b a
  b=$(value "$1" "$tmp/before.txt"); a=$(value "$1" "$tmp/after.txt")
  /usr/bin/python3 -c "import sys; sys.exit(0 if float('$a') - float('$b') == $2 else 1)" ||
    fail "$1 went from $b to $a, expected +$2"
  echo "ok: $1 $b -> $a"
}
moved hstsim_sim_steps_total 500
moved hstsim_commands_total 3
moved hstsim_commands_refused_total 1
moved hstsim_command_queue_full_total 0
grep -q '^hstsim_http_requests_total{code="200",route="POST /api/control"} 2$' "$tmp/after.txt" ||
  fail "no hstsim_http_requests_total for the two POST /api/control"

# 3. The shipped scrape configuration, and a real Prometheus scraping with it.
mkdir "$tmp/prom"
sed "s/127\.0\.0\.1:8080/127.0.0.1:$HSTSIM_PORT/" "$src/docker/prometheus/prometheus.yml" >"$tmp/prom/prometheus.yml"
grep -q "127.0.0.1:$HSTSIM_PORT" "$tmp/prom/prometheus.yml" || fail "the example's target 127.0.0.1:8080 is gone"
sed -i 's/^  scrape_interval: .*/  scrape_interval: 1s/' "$tmp/prom/prometheus.yml"
printf '%s\n' "$token" >"$tmp/prom/hstsim.token"
promtool check config "$tmp/prom/prometheus.yml" || fail "promtool check config rejects docker/prometheus/prometheus.yml"
prom_port=$(/usr/bin/python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1])')
prometheus --config.file="$tmp/prom/prometheus.yml" --storage.tsdb.path="$tmp/prom/data" \
  --web.listen-address="127.0.0.1:$prom_port" >"$tmp/prom/log" 2>&1 &
prom_pid=$!
health=
for _ in $(seq 300); do
  health=$(curl -s "http://127.0.0.1:$prom_port/api/v1/targets" | /usr/bin/python3 -c '
import json, sys
try: t = json.load(sys.stdin)["data"]["activeTargets"]
except Exception: sys.exit(0)
print(" ".join(x["health"] + ":" + x["lastError"] for x in t))')
  case "$health" in up:*) break ;; esac
  kill -0 "$prom_pid" 2>/dev/null || { cat "$tmp/prom/log"; fail "prometheus exited"; }
  sleep 0.1
done
case "$health" in up:*) ;; *) tail -20 "$tmp/prom/log"; fail "Prometheus never scraped hstsim: target '$health'" ;; esac
q=$(curl -s "http://127.0.0.1:$prom_port/api/v1/query?query=hstsim_sim_steps_total" |
  /usr/bin/python3 -c 'import json,sys; r=json.load(sys.stdin)["data"]["result"]; print(r[0]["value"][1] if r else "")')
[ -n "$q" ] && [ "${q%%.*}" -ge 500 ] || fail "Prometheus has hstsim_sim_steps_total = '$q', expected >= 500"
echo "ok: Prometheus scraped 127.0.0.1:$HSTSIM_PORT with the bearer token: up, hstsim_sim_steps_total = $q"
echo "1 passed, 0 failed"
