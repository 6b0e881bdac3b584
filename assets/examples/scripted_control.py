#!/usr/bin/env python3
"""Scripted control of a running `hstsim serve` (standard library only).

Loads a preset, schedules a stuck motor at a simulated time, changes a gain, runs at a speed
until a horizon, pauses, and saves the trace (CSV) and the session (a scenario file that
`hstsim run` replays bit for bit).

    ./dev.sh serve &                      # in another terminal
    assets/examples/scripted_control.py --url http://127.0.0.1:8080 --out /tmp/hstsim-demo
"""
import argparse
import json
import os
import time
import urllib.error
import urllib.request


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--url", default="http://127.0.0.1:8080")
    ap.add_argument("--token", default=os.environ.get("HSTSIM_TOKEN", ""), help="bearer token, if the server has one")
    ap.add_argument("--preset", default="paper-case2")
    ap.add_argument("--fault-at", type=float, default=300.0, help="simulated time of the stuck motor [s]")
    ap.add_argument("--horizon", type=float, default=900.0, help="stop at this simulated time [s]")
    ap.add_argument("--speed", default="100", help="1..1000 or max")
    ap.add_argument("--out", default=".")
    a = ap.parse_args()

    def call(method, path, body=None):
        headers = {"Content-Type": "application/json"}
        if a.token:
            headers["Authorization"] = "Bearer " + a.token
        data = None if body is None else json.dumps(body).encode()
        req = urllib.request.Request(a.url + path, data=data, headers=headers, method=method)
        try:
            with urllib.request.urlopen(req, timeout=10) as r:
                raw = r.read()
                return json.loads(raw) if r.headers.get_content_type() == "application/json" else raw
        except urllib.error.HTTPError as e:
            err = json.loads(e.read())["error"]
            raise SystemExit(f"{method} {path}: {e.code} {err['field']}: {err['message']}")

    call("POST", "/api/scenario", {"preset": a.preset})
    fault = call("POST", "/api/faults", {"motor": 3, "force": [{"const": 2e5}], "at": a.fault_at})
    print(f"fault {fault['id']}: motor 3 stuck at 200 kN from t = {a.fault_at} s")
    call("POST", "/api/gains", {"r2": 2.5})
    speed = "max" if a.speed == "max" else float(a.speed)
    call("POST", "/api/speed", {"factor": speed})
    call("POST", "/api/control", {"action": "start"})
    while (state := call("GET", "/api/state"))["t"] < a.horizon and state["status"] == "ok":
        time.sleep(0.2)
    call("POST", "/api/control", {"action": "pause"})
    state = call("GET", "/api/state")
    est = state["estimates"]["healthy_est"]
    print(f"paused at t = {state['t']:.1f} s, |e| = {abs(state['sample']['e']) * 1e3:.2f} mm, "
          f"healthy motors {state['sample']['healthy']:.0f}, estimated {'-' if est is None else f'{est:.2f}'}")

    os.makedirs(a.out, exist_ok=True)
    t1 = state["t"]
    with open(os.path.join(a.out, "trace.csv"), "wb") as f:
        f.write(call("GET", f"/api/trace?format=csv&from={max(0.0, t1 - 600)}&to={t1}&max_points=1000000"))
    with open(os.path.join(a.out, "session.json"), "w") as f:
        json.dump(call("GET", "/api/session/scenario"), f, indent=2)
    print(f"wrote {a.out}/trace.csv and {a.out}/session.json (replay: hstsim run --scenario {a.out}/session.json)")


if __name__ == "__main__":
    main()
