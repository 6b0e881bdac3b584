#!/usr/bin/env bash
# The README's scripted-control example against a real server, then its session replayed.
#   example_script_test.sh HSTSIM
set -euo pipefail
bin=$1
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d)
. "$here/serve_helper.sh"
start_hstsim "$bin"
trap 'stop_hstsim; rm -rf "$tmp"' EXIT
port=$HSTSIM_PORT
/usr/bin/python3 "$here/../../assets/examples/scripted_control.py" --url "http://127.0.0.1:$port" --speed max \
  --fault-at 300 --horizon 400 --out "$tmp/out"
test "$(wc -l < "$tmp/out/trace.csv")" -gt 1000
grep -q '"op": "fault"' "$tmp/out/session.json"
"$bin" run --quiet --scenario "$tmp/out/session.json" --duration 400 --out "$tmp/replay"
test -s "$tmp/replay/metrics.json"
echo "example script: ok"
