#!/usr/bin/env bash
# Start-up cost of the hstsim binary: wall time and CPU time (user + system) as medians of N runs,
# and the largest peak RSS of the N, for three commands that render nothing and write no MAT file:
#   hstsim --version
#   hstsim run --scenario paper-case1 --duration 0.001
#   hstsim batch: one sample of paper-case1, 0.001 s, as the shard worker of a campaign (a whole
#                 campaign draws its plots at the end, which loads the render module)
# and, for comparison, the same run with --format mat (which opens the MAT module).
#
#   tests/bench/startup.sh [BINARY] [N]     (default build/release/server/hstsim, 21 runs)
#
# Each run is spawned and reaped with wait4 (microsecond CPU times); the peak RSS is
# /usr/bin/time's %M (the spawning Python's own pages would count in wait4's). The CPU time is less
# disturbed than the wall time on a shared machine; /bin/true, spawned the same way, is the floor.
# Figures go to tests/bench/RESULTS.md with the machine's load (uptime) and the commit.
set -euo pipefail
bin=$(realpath "${1:-build/release/server/hstsim}")
n=${2:-21}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

echo "binary: $bin"
echo "runs:   $n each; load before: $(uptime | sed 's/.*load average: //')"
/usr/bin/python3 - "$bin" "$n" "$work" <<'PY'
import os, shutil, statistics, subprocess, sys, time

binary, n, work = sys.argv[1], int(sys.argv[2]), sys.argv[3]
out = os.path.join(work, "out")
rss_file = os.path.join(work, "rss")
run = [binary, "run", "--scenario", "paper-case1", "--duration", "0.001", "--quiet", "--out", out]
commands = [
    ("/bin/true (the floor)", ["/bin/true"]),
    ("--version", [binary, "--version"]),
    ("run --duration 0.001", run),
    ("batch, 1 sample, shard 0/2",
     [binary, "batch", "--scenario", "paper-case1", "--duration", "0.001", "--samples", "1",
      "--vary", "train.mass=uniform(1,2)", "--shard", "0/2", "--quiet", "--out", out]),
    ("run --duration 0.001 --format mat", run + ["--format", "mat"]),
]
for name, argv in commands:
    walls, cpus, rss = [], [], 0
    for _ in range(n):
        shutil.rmtree(out, ignore_errors=True)
        t0 = time.perf_counter()
        p = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        _, status, ru = os.wait4(p.pid, 0)
        walls.append(time.perf_counter() - t0)
        if os.waitstatus_to_exitcode(status) != 0:
            sys.exit(f"{name}: exit status {os.waitstatus_to_exitcode(status)}")
        cpus.append(ru.ru_utime + ru.ru_stime)
        shutil.rmtree(out, ignore_errors=True)
        subprocess.run(["/usr/bin/time", "-f", "%M", "-o", rss_file] + argv, stdout=subprocess.DEVNULL,
                       stderr=subprocess.DEVNULL, check=True)
        with open(rss_file) as f:
            rss = max(rss, int(f.read().split()[-1]))
    print(f"{name:34s} wall {statistics.median(walls) * 1e3:6.1f} ms  cpu {statistics.median(cpus) * 1e3:6.1f} ms"
          f"  peak RSS {rss / 1024:5.1f} MB")
PY
echo "load after: $(uptime | sed 's/.*load average: //')"
