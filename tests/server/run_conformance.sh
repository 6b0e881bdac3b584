#!/usr/bin/env bash
# Starts `hstsim serve` with the given extra options, runs the Autobahn-style conformance cases
# against it, stops it. Exit status: the conformance run's.
#   run_conformance.sh HSTSIM WS_CONFORMANCE [serve options...]
set -u
bin=$1
conf=$2
shift 2
. "$(dirname "$0")/serve_helper.sh"
start_hstsim "$bin" "$@" || exit 1
"$conf" "$HSTSIM_PORT"
status=$?
stop_hstsim
exit $status
