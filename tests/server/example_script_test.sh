#!/usr/bin/env bash
# The README's scripted-control example against a real server, then its session replayed.
#   example_script_test.sh HSTSIM
set -euo pipefail
bin=$1
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d)
log="$tmp/serve.log"
"$bin" serve --port 0 >"$log" 2>&1 &
pid=$!
trap 'kill $pid 2>/dev/null || true; rm -rf "$tmp"' EXIT
for _ in $(seq 600); do grep -q "http://127.0.0.1:" "$log" && break; sleep 0.05; done  # sanitizer builds start slowly
port=$(sed -n 's|.*http://127.0.0.1:\([0-9]*\)/.*|\1|p' "$log" | head -1)
/usr/bin/python3 "$here/../../assets/examples/scripted_control.py" --url "http://127.0.0.1:$port" --speed max \
  --fault-at 300 --horizon 400 --out "$tmp/out"
test "$(wc -l < "$tmp/out/trace.csv")" -gt 1000
grep -q '"op": "fault"' "$tmp/out/session.json"
"$bin" run --quiet --scenario "$tmp/out/session.json" --duration 400 --out "$tmp/replay"
test -s "$tmp/replay/metrics.json"
echo "example script: ok"
