# Sourced by the scripts that need a live `hstsim serve` on a free port.
#   start_hstsim BIN [serve options...]   sets HSTSIM_PID, HSTSIM_PORT, HSTSIM_URL
#   stop_hstsim                           SIGTERM, wait; returns the server's exit status
start_hstsim() {
  local bin=$1
  shift
  HSTSIM_LOG=$(mktemp)
  "$bin" serve --port 0 "$@" >"$HSTSIM_LOG" 2>&1 &
  HSTSIM_PID=$!
  # The address line, not any "serving": sanitizer builds take seconds to get there.
  for _ in $(seq 600); do grep -q "http://127.0.0.1:" "$HSTSIM_LOG" && break; sleep 0.05; done
  HSTSIM_PORT=$(sed -n 's|.*http://127.0.0.1:\([0-9]*\)/.*|\1|p' "$HSTSIM_LOG" | head -1)
  if [ -z "$HSTSIM_PORT" ]; then
    echo "hstsim serve did not start:" >&2
    cat "$HSTSIM_LOG" >&2
    return 1
  fi
  HSTSIM_URL=http://127.0.0.1:$HSTSIM_PORT
}

stop_hstsim() {
  local status=0
  kill -TERM "$HSTSIM_PID" 2>/dev/null || true
  wait "$HSTSIM_PID" 2>/dev/null || status=$?
  rm -f "$HSTSIM_LOG"
  return $status
}
