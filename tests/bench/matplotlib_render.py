#!/usr/bin/python3
"""The reference for render_bench: matplotlib (Agg) drawing the same figure from the same data.

    /usr/bin/python3 tests/bench/matplotlib_render.py DIR [--repeat N] [--out FILE.png]

DIR holds the columns render_bench --dump-dir=DIR wrote (t, x, xm, e as raw little-endian
float64, 2,000,001 samples each for paper-case2, and intervals.txt). The figure matches hstsim's
default snapshot: 1280x720 px, a title, a mode and a fault row, two panels sharing the time axis
(position in km with the reference dashed, tracking error), shaded modes and faults, grids,
legends, axis titles. matplotlib's defaults are kept, path simplification included (it is on by
default and is what makes 2M-point lines tractable in Agg at all).

Timed: building the figure, plotting and savefig to PNG, best of --repeat runs. Not timed:
importing matplotlib and reading the data. Prints `matplotlib_ms=<best>`.
Use /usr/bin/python3 (Debian's python3-matplotlib); a pyenv python3 on PATH does not see it.
"""
import argparse
import os
import sys
import tempfile
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def load(d):
    cols = {k: np.fromfile(os.path.join(d, k + ".f64"), dtype="<f8") for k in ("t", "x", "xm", "e")}
    intervals = []
    with open(os.path.join(d, "intervals.txt")) as f:
        for line in f:
            kind, t0, t1, label = line.rstrip("\n").split(" ", 3)
            intervals.append((kind, float(t0), float(t1), label))
    return cols, intervals


def draw(cols, intervals, out):
    t = cols["t"]
    fig = plt.figure(figsize=(12.8, 7.2), dpi=100)
    grid = fig.add_gridspec(4, 1, height_ratios=[0.35, 0.35, 5, 5], hspace=0.35)
    modes_ax = fig.add_subplot(grid[0])
    faults_ax = fig.add_subplot(grid[1], sharex=modes_ax)
    ax1 = fig.add_subplot(grid[2], sharex=modes_ax)
    ax2 = fig.add_subplot(grid[3], sharex=modes_ax)
    fig.suptitle("paper-case2")
    k = 0
    for kind, t0, t1, label in intervals:
        if kind == "mode":
            modes_ax.axvspan(t0, t1, color=("#d6e2f2", "#bacde8")[k % 2])
            modes_ax.text((t0 + t1) / 2, 0.5, label, ha="center", va="center", fontsize=8)
            if k % 2:
                for ax in (ax1, ax2):
                    ax.axvspan(t0, t1, color="#ecf1f8", zorder=0)
            k += 1
        else:
            faults_ax.axvspan(t0, t1, color="#f2bebe")
            faults_ax.text(t0, 0.5, " " + label, ha="left", va="center", fontsize=8, clip_on=True)
            for ax in (ax1, ax2):
                ax.axvspan(t0, t1, color="#d62728", alpha=0.11, zorder=0)
    for ax, name in ((modes_ax, "mode"), (faults_ax, "fault")):
        ax.set_yticks([])
        ax.set_ylabel(name, rotation=0, ha="right", va="center", fontsize=8)
        ax.tick_params(labelbottom=False, bottom=False)
    ax1.plot(t, cols["x"] / 1e3, label="x (train)", lw=1.5)
    ax1.plot(t, cols["xm"] / 1e3, "--", label="x_m (reference)", lw=1.5)
    ax1.set_title("position", loc="left", fontsize=10)
    ax1.set_ylabel("x [km]")
    ax1.legend(loc="upper right")
    ax1.grid(True, color="#e2e2e6")
    ax1.tick_params(labelbottom=False)
    ax2.plot(t, cols["e"], label="e = x - x_m", lw=1.5)
    ax2.set_title("position tracking error", loc="left", fontsize=10)
    ax2.set_ylabel("e [m]")
    ax2.set_xlabel("t [s]")
    ax2.legend(loc="upper right")
    ax2.grid(True, color="#e2e2e6")
    ax2.set_xlim(t[0], t[-1])
    fig.savefig(out, dpi=100)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("dir")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--out", help="keep the PNG here (default: a temporary file)")
    a = ap.parse_args()
    cols, intervals = load(a.dir)
    if len(cols["t"]) < 2:
        sys.exit("matplotlib_render: no data in " + a.dir)
    out = a.out or os.path.join(tempfile.mkdtemp(), "matplotlib.png")
    best = float("inf")
    for _ in range(a.repeat):
        t0 = time.perf_counter()
        draw(cols, intervals, out)
        best = min(best, time.perf_counter() - t0)
    from PIL import Image  # noqa: E402  (python3-pil, a dependency of python3-matplotlib)

    w, h = Image.open(out).size
    print(f"samples_per_series={len(cols['t'])} size={w}x{h} png={out}")
    print(f"matplotlib_ms={best * 1e3:.1f}")


if __name__ == "__main__":
    main()
