"""Prometheus histograms over a window: two scrapes of /metrics, and for each named histogram
the observations between them, their p50 and p99 (interpolated within a bucket, as PromQL's
histogram_quantile does, so only as fine as the buckets) and how many exceeded a bound.
  /usr/bin/python3 tests/bench/histogram_window.py BEFORE AFTER OVER_S NAME...
"""
import re
import sys


def buckets(path, name):
    """{le: cumulative count} of `name`'s unlabelled series, or None if the scrape has none."""
    out = {}
    pat = re.compile(r'^' + re.escape(name) + r'_bucket\{le="([^"]+)"\} (\S+)$')
    with open(path) as f:
        for line in f:
            m = pat.match(line.strip())
            if m:
                out[float(m.group(1))] = float(m.group(2))
    return out or None


def quantile(q, bounds, counts):
    total = counts[-1]
    rank = q * total
    lower, below = 0.0, 0.0
    for le, c in zip(bounds, counts):
        if c >= rank:
            if le == float("inf"):
                return lower  # beyond the last bound: PromQL answers the last finite one as well
            return lower + (le - lower) * (rank - below) / max(c - below, 1e-12)
        lower, below = le, c
    return lower


def main():
    before, after, over = sys.argv[1], sys.argv[2], float(sys.argv[3])
    for name in sys.argv[4:]:
        a, b = buckets(before, name), buckets(after, name)
        if a is None or b is None:
            print(f"  {name}: not exposed by this build")
            continue
        bounds = sorted(b)
        counts = [b[le] - a.get(le, 0.0) for le in bounds]
        n = counts[-1]
        if n <= 0:
            print(f"  {name}: nothing observed")
            continue
        within = max((c for le, c in zip(bounds, counts) if le <= over), default=0.0)
        print(f"  {name}: {int(n)} in the steady state, p50 {1e3 * quantile(0.5, bounds, counts):.1f} "
              f"p99 {1e3 * quantile(0.99, bounds, counts):.1f} ms (within its buckets), "
              f"{int(n - within)} over {1e3 * over:.0f} ms")


if __name__ == "__main__":
    main()
