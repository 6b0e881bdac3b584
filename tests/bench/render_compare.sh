#!/usr/bin/env bash
# hstsim's snapshot renderer against matplotlib (Agg) on the same figure of the same data: a
# 1280x720 PNG of paper-case2 recorded at every step (2,000,001 samples per series), two panels
# (position with reference, tracking error). Prints both times and the ratio.
#   BUILD=build/release tests/bench/render_compare.sh     (BUILD defaults to build/release)
# Needs the render_bench target built, and python3-matplotlib (.ci/apt-packages group bench).
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${BUILD:-build/release}
bench="$build/tests/bench/render_bench"
[ -x "$bench" ] || { echo "render_compare: $bench is missing (cmake --build $build --target render_bench)" >&2; exit 2; }
py=/usr/bin/python3  # Debian's, which sees python3-matplotlib
"$py" -c 'import matplotlib' 2>/dev/null || { echo "render_compare: python3-matplotlib is missing (apt-get install python3-matplotlib)" >&2; exit 2; }

data=$(mktemp -d)
trap 'rm -rf "$data"' EXIT
"$bench" --dump-dir="$data" --benchmark_filter='^BM_RenderFullRun/distance_error/' \
  --benchmark_format=json --benchmark_out="$data/bench.json" --benchmark_out_format=json >/dev/null
hstsim_ms=$("$py" -c '
import json, sys
b = json.load(open(sys.argv[1]))["benchmarks"][0]
scale = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}[b["time_unit"]]
print("%.2f" % (b["real_time"] * scale))' "$data/bench.json")
mpl_out=$("$py" tests/bench/matplotlib_render.py "$data" --repeat 3)
mpl_ms=$(sed -n 's/^matplotlib_ms=//p' <<<"$mpl_out")
echo "figure: 1280x720 PNG, paper-case2 at every step (2,000,001 samples per series, 3 series)"
echo "hstsim (OSMesa, render + PNG encode, mean of Google Benchmark runs): ${hstsim_ms} ms"
echo "matplotlib $("$py" -c 'import matplotlib; print(matplotlib.__version__)') (Agg, figure + plot + savefig, best of 3): ${mpl_ms} ms"
echo "ratio: $("$py" -c "print(f'{$mpl_ms / $hstsim_ms:.0f}')")x faster"
