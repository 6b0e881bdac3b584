#!/usr/bin/env bash
# The README's energy and comfort table: adaptive, fixed_gain and pid on paper-case2 and on the
# Neustadt - Bergheim line (motor 1 fails halfway, anti_windup freeze), each run as the preset
# gives it but for the controller kind.
#   tests/bench/ride_table.sh [path/to/hstsim]      (default: the release build of ./dev.sh build)
set -euo pipefail
bin=${1:-build/release/server/hstsim}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
echo "| scenario | controller | drawn [kWh] | returned [kWh] | net [kWh/km] | max \|jerk\| [m/s^3] | RMS jerk [m/s^3] | \|jerk\| > 1 m/s^3 [s] | worst delay [s] | worst stop error [m] |"
echo "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|"
for sc in paper-case2 assets/lines/neustadt-bergheim-motor-failure-freeze.scenario.json; do
  for ctl in adaptive fixed_gain pid; do
    dir="$out/$(basename "$sc" .json)-$ctl"
    status=0
    "$bin" run --scenario "$sc" --controller "$ctl" --out "$dir" --quiet 2>/dev/null || status=$?
    /usr/bin/python3 - "$dir/metrics.json" "$ctl" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))
ctl = sys.argv[2]
mark = "" if m["status"] == "finished" else f" ({m['status']} at {m.get('diverged_at', 0):.0f} s)"
name = m["scenario"]
def opt(v, f):
    return "-" if v is None else format(v, f)
missed = f" ({m['stations_missed']} missed)" if m["stations"] and m["stations_missed"] else ""
print(f"| {name} | {ctl}{mark} | {m['energy_drawn_kwh']:.1f} | {m['energy_returned_kwh']:.1f} | "
      f"{m['energy_net_kwh_per_km']:.2f} | {m['max_abs_jerk']:.2f} | {m['rms_jerk']:.3f} | "
      f"{m['jerk_above_comfort_s']:.1f} | {opt(m['worst_delay_s'], '.2f')}{missed} | {opt(m['worst_stop_error_m'], '.3f')} |")
PY
  done
done
