#!/usr/bin/env bash
# The example snapshots under assets/snapshots/: every preset's track plot (default panels,
# 1280x720, light theme), plus paper-case2 with all five panels in the print theme, paper-case2
# with three controllers compared, and the example line (assets/lines/) with its profile strip.
#   BUILD=build/release tests/bench/make_snapshots.sh     (BUILD defaults to build/release)
# Each is `hstsim snapshot` on a headless run recorded at every step.
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${BUILD:-build/release}
hstsim="$build/server/hstsim"
[ -x "$hstsim" ] || { echo "make_snapshots: $hstsim is missing (cmake --build $build --target hstsim)" >&2; exit 2; }
out=assets/snapshots
mkdir -p "$out"
for file in assets/scenarios/*.json; do
  preset=$(basename "$file" .json)
  "$hstsim" snapshot --scenario "$preset" --out "$out/$preset.png"
  echo "$out/$preset.png"
done
"$hstsim" snapshot --scenario paper-case2 --theme print --width 1280 --height 1000 \
  --panels distance,error,speed_error,force,healthy --out "$out/paper-case2-all-panels-print.png"
echo "$out/paper-case2-all-panels-print.png"
"$hstsim" snapshot --scenario paper-case2 --compare adaptive,fixed_gain,pid \
  --panels distance,error,speed_error,force --out "$out/paper-case2-compare.png"
echo "$out/paper-case2-compare.png"
"$hstsim" snapshot --scenario assets/lines/neustadt-bergheim-motor-failure-freeze.scenario.json \
  --panels distance,error,force --out "$out/neustadt-bergheim-freeze.png"
echo "$out/neustadt-bergheim-freeze.png"
