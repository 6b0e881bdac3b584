#!/usr/bin/env bash
# The README's campaign over faults with a plugin ("From nothing to a campaign over faults"):
# runs the documented command line, read from the README itself, in a directory laid out as the
# repository's top (assets/, build/release/), and checks the README's table against the
# summary.json it writes.
#   readme_plugin_campaign_test.sh HSTSIM SOURCE_DIR BINARY_DIR
set -euo pipefail
bin=$1 src=$2 build=$3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cmd=$(grep -E '^ +hstsim batch --spec assets/campaigns/paper-case2-faults-sliding-mode\.json ' "$src/README.md" | sed -E 's/^ +//')
test -n "$cmd" || { echo "the README has no such command"; exit 1; }
mkdir -p "$tmp/build"
ln -s "$src/assets" "$tmp/assets"
ln -s "$build" "$tmp/build/release"
echo "running: $cmd"
(cd "$tmp" && PATH="$(dirname "$bin"):$PATH" && eval "$cmd")
# The table rows as the README prints them (mm, kN), from summary.json.
/usr/bin/python3 - "$tmp/faults/summary.json" "$src/README.md" <<'PY'
import json, sys
summary = json.load(open(sys.argv[1]))
readme = [line.strip() for line in open(sys.argv[2])]
assert list(summary["controllers"]) == ["adaptive", "sliding_mode"], list(summary["controllers"])
for name, c in summary["controllers"].items():
    e, r, f = c["max_abs_e_after_100s"], c["rms_e"], c["max_abs_F"]
    row = "| %s | %d / %d / %d | %.1f / **%.1f** / %.1f / %.1f | %.2f / %.2f | %.0f / %.0f |" % (
        name, c["finished"], c["diverged"], c["invalid"], e["p5"] * 1e3, e["p50"] * 1e3, e["p95"] * 1e3,
        e["max"] * 1e3, r["p50"] * 1e3, r["p95"] * 1e3, f["p50"] * 1e-3, f["max"] * 1e-3)
    assert row in readme, "the README's table lacks: " + row
    print("README row checked:", row)
PY
echo "readme plugin campaign: ok"
