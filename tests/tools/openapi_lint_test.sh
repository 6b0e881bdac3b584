#!/usr/bin/env bash
# The OpenAPI document as a live `hstsim serve` serves it (at the root and under --base-path),
# linted by Redocly CLI with server/http/redocly.yaml (the `recommended` rules): no error and no
# warning allowed. The same document with one operationId removed must then fail, so the lint is
# known to run over it.
#   openapi_lint_test.sh HSTSIM SOURCE_DIR
set -u
bin=$1
src=$2
redocly=$src/web/node_modules/.bin/redocly
[ -x "$redocly" ] || { echo "FAIL: $redocly is missing (npm ci in web/)"; exit 1; }
export REDOCLY_TELEMETRY=off REDOCLY_SUPPRESS_UPDATE_NOTICE=true NO_UPDATE_NOTIFIER=1
. "$src/tests/server/serve_helper.sh"
tmp=$(mktemp -d)
cleanup() { [ -n "${HSTSIM_PID:-}" ] && stop_hstsim; rm -rf "$tmp"; }
trap cleanup EXIT
fail() { echo "FAIL: $*"; exit 1; }

lint() {  # FILE: 0 when Redocly reports no error and no warning
  "$redocly" lint --config "$src/server/http/redocly.yaml" --format stylish "$1" >"$tmp/lint.out" 2>&1
  local status=$?
  cat "$tmp/lint.out"
  [ $status -eq 0 ] && ! grep -Eq '(error|warning) +[A-Za-z0-9-]+ |You have' "$tmp/lint.out" && grep -q 'is valid' "$tmp/lint.out"
}

for mount in / /hstsim/; do
  if [ "$mount" = / ]; then start_hstsim "$bin" || exit 1; else start_hstsim "$bin" --base-path "$mount" || exit 1; fi
  curl -sf "$HSTSIM_URL${mount}api/openapi.json" -o "$tmp/openapi.json" || fail "GET ${mount}api/openapi.json"
  stop_hstsim || fail "hstsim serve did not stop cleanly"
  HSTSIM_PID=
  lint "$tmp/openapi.json" || fail "redocly lint rejects the document served at ${mount}api/openapi.json"
  echo "ok: the document served under $mount passes redocly lint (recommended)"
done

/usr/bin/python3 - "$tmp/openapi.json" "$tmp/broken.json" <<'PY'
import json, sys
doc = json.load(open(sys.argv[1]))
del doc["paths"]["/api/state"]["get"]["operationId"]
json.dump(doc, open(sys.argv[2], "w"), indent=1)
PY
lint "$tmp/broken.json" && fail "redocly lint accepted an operation without operationId"
grep -q operation-operationId "$tmp/lint.out" || fail "the broken document failed, but not for its missing operationId"
echo "ok: the same document without one operationId is rejected"
echo "1 passed, 0 failed"
