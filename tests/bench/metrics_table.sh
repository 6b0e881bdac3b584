#!/usr/bin/env bash
# The README's metrics table: every paper preset with the adaptive law and the two baselines
# (fixed-gain backstepping with the initial estimates, PID), 2000 s at dt = 1 ms each.
#   tests/bench/metrics_table.sh [path/to/hstsim]      (./dev.sh metrics-table builds it first)
set -euo pipefail
bin=${1:-build/release/server/hstsim}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
echo "| preset | controller | max \|e\| after 100 s [mm] | final \|e\| [mm] | RMS e [mm] | max \|e_v\| [m/s] | max \|F\| [kN] | nu0 sign changes [1/s] | wall [s] |"
echo "|---|---|---:|---:|---:|---:|---:|---:|---:|"
for k in 1 2 3 4 5; do
  for ctl in adaptive fixed_gain pid; do
    dir="$out/$k-$ctl"
    status=0
    "$bin" run --scenario "paper-case$k" --controller "$ctl" --out "$dir" --quiet 2>/dev/null || status=$?
    /usr/bin/python3 - "$dir/metrics.json" "$k" "$ctl" "$status" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))
k, ctl, status = sys.argv[2], sys.argv[3], sys.argv[4]
mark = "" if m["status"] == "finished" else f" ({m['status']} at {m.get('diverged_at', 0):.0f} s)"
print(f"| paper-case{k} | {ctl}{mark} | {m['max_abs_e_after_100s']*1e3:.2f} | {m['final_abs_e']*1e3:.3f} | "
      f"{m['rms_e']*1e3:.2f} | {m['max_abs_ev']:.3f} | {m['max_abs_F']/1e3:.0f} | {m['chattering_hz']:.1f} | {m['wall_s']:.2f} |")
PY
  done
done
