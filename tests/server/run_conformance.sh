#!/usr/bin/env bash
# Starts `hstsim serve` with the given extra options, runs the Autobahn-style conformance cases
# against it, stops it. Exit status: the conformance run's.
#   run_conformance.sh HSTSIM WS_CONFORMANCE [serve options...]
set -u
bin=$1
conf=$2
shift 2
log=$(mktemp)
"$bin" serve --port 0 "$@" >"$log" 2>&1 &
pid=$!
for _ in $(seq 600); do grep -q "http://127.0.0.1:" "$log" && break; sleep 0.05; done  # sanitizer builds start slowly
port=$(sed -n 's|.*http://127.0.0.1:\([0-9]*\)/.*|\1|p' "$log" | head -1)
"$conf" "$port"
status=$?
kill -TERM $pid
wait $pid
rm -f "$log"
exit $status
