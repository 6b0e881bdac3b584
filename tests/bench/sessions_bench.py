#!/usr/bin/env python3
"""Sessions at scale, against the real `hstsim serve`: N sessions running at 1x, each with one
WebSocket viewer on its /s/ID/ws (tests/bench/ws_load, a Beast client on two threads: a Python
client of 100 connections measures itself), for a while; then every session's real-time factor
(from its own GET /s/ID/api/state) and the viewers' batches per second, gaps and losses; the
server's resident memory per idle session and its threads (as ps -o nlwp counts them); and the
RSS before and after many create/delete cycles. A benchmark, not a test: it prints figures and asserts nothing about them. Loopback
only; everything it starts it stops.

    /usr/bin/python3 tests/bench/sessions_bench.py BUILD [SESSIONS=100] [SECONDS=10] [CYCLES=1000]

BUILD is a build folder (build/release). Figures depend on the cores (the sessions step on the
server's pool of --sim-threads, one per core by default; the viewers and the server share the
same cores), on the load besides, and on the scenario (paper-case2). tests/bench/RESULTS.md keeps what was measured."""

import json
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time
import urllib.request


def proc_status(pid, field):
    """A number of /proc/PID/status: VmRSS (KiB), Threads."""
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            if line.startswith(field + ":"):
                return int(line.split()[1])
    return -1


class Server:
    def __init__(self, binary, sessions):
        self.proc = subprocess.Popen(
            [binary, "serve", "--port", "0", "--scenario", "paper-case2", "--no-root-session",
             "--max-sessions", str(sessions + 10)],
            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        m = re.search(r"http://127\.0\.0\.1:(\d+)/", self.proc.stdout.readline())
        if not m:
            self.stop()
            raise SystemExit("the server did not say where it listens")
        self.port = int(m.group(1))
        self.base = f"http://127.0.0.1:{self.port}"

    def call(self, method, path, body=None, token=None):
        headers = {}
        data = None
        if body is not None:
            data = json.dumps(body).encode()
            headers["Content-Type"] = "application/json"
        if token:
            headers["Authorization"] = f"Bearer {token}"
        req = urllib.request.Request(self.base + path, data=data, headers=headers, method=method)
        with urllib.request.urlopen(req, timeout=30) as r:
            return r.status, json.loads(r.read() or b"null")

    def stop(self):
        self.proc.terminate()
        try:
            self.proc.wait(timeout=20)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()


def median(xs):
    return statistics.median(xs) if xs else float("nan")


def main():
    build = sys.argv[1]
    binary = os.path.join(build, "server", "hstsim")
    ws_load = os.path.join(build, "tests", "bench", "ws_load")
    n = int(sys.argv[2]) if len(sys.argv) > 2 else 100
    seconds = float(sys.argv[3]) if len(sys.argv) > 3 else 10.0
    cycles = int(sys.argv[4]) if len(sys.argv) > 4 else 1000
    srv = Server(binary, n)
    try:
        time.sleep(0.5)
        rss0, threads0 = proc_status(srv.proc.pid, "VmRSS"), proc_status(srv.proc.pid, "Threads")
        t0 = time.monotonic()
        made = [srv.call("POST", "/api/sessions")[1] for _ in range(n)]
        create_ms = (time.monotonic() - t0) * 1e3 / n
        time.sleep(1.0)
        rss1, threads1 = proc_status(srv.proc.pid, "VmRSS"), proc_status(srv.proc.pid, "Threads")
        for s in made:
            srv.call("POST", f"/s/{s['id']}/api/control", {"action": "start"}, s["token"])
        with tempfile.NamedTemporaryFile("w", suffix=".txt", delete=False) as f:
            f.write("".join(f"/s/{s['id']}/ws\n" for s in made))
            targets = f.name
        try:
            viewers = subprocess.run([ws_load, str(srv.port), str(n), str(seconds), "30", "30", "json"],
                                     env={**os.environ, "WS_LOAD_TARGETS": targets}, capture_output=True, text=True,
                                     timeout=seconds + 120)
        finally:
            os.unlink(targets)
        rtf = [srv.call("GET", f"/s/{s['id']}/api/state")[1]["realtime_factor"] for s in made]
        rss_running = proc_status(srv.proc.pid, "VmRSS")
        for s in made:
            srv.call("DELETE", f"/api/sessions/{s['id']}", token=s["token"])
        # Create/delete cycles: the first tenth warms the allocator up, the rest must not grow it.
        warm = max(1, cycles // 10)
        for i in range(cycles):
            if i == warm:
                rss_warm = proc_status(srv.proc.pid, "VmRSS")
            s = srv.call("POST", "/api/sessions")[1]
            srv.call("DELETE", f"/api/sessions/{s['id']}", token=s["token"])
        rss_end = proc_status(srv.proc.pid, "VmRSS")
        out = {
            "sessions": n,
            "create_ms_each": round(create_ms, 2),
            "idle_rss_kib_each": round((rss1 - rss0) / n, 1), "threads_before": threads0, "threads_with_sessions": threads1,
            "rtf_min": round(min(rtf), 3), "rtf_median": round(median(rtf), 3), "rtf_max": round(max(rtf), 3),
            "viewers": viewers.stdout.strip().splitlines(),
            "rss_kib_start": rss0, "rss_kib_running": rss_running,
            "cycles": cycles, "rss_kib_after_warmup": rss_warm, "rss_kib_after_cycles": rss_end,
        }
        print(json.dumps(out, indent=1))
    finally:
        srv.stop()


if __name__ == "__main__":
    main()
