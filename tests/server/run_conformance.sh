#!/usr/bin/env bash
# Starts `hstsim serve` with the given extra options, runs the Autobahn-style conformance cases
# against it, stops it.
#   run_conformance.sh HSTSIM WS_CONFORMANCE [--expect-fail ID,ID,...] [serve options...]
# Exit status 0 only when the server started, the conformance run failed exactly the cases named
# by --expect-fail (none by default), and the server then shut down cleanly on SIGTERM.
set -u
bin=$1
conf=$2
shift 2
expect=()
if [ "${1:-}" = --expect-fail ]; then
  expect=(--expect-fail "$2")
  shift 2
fi
. "$(dirname "$0")/serve_helper.sh"
start_hstsim "$bin" "$@" || exit 1
"$conf" "$HSTSIM_PORT" "${expect[@]}"
status=$?
server_status=0
stop_hstsim || server_status=$?
if [ "$server_status" -ne 0 ]; then
  echo "hstsim serve exited with status $server_status after the run" >&2
  [ "$status" -eq 0 ] && status=1
fi
exit $status
