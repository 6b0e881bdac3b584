#!/usr/bin/env python3
"""Three `hstsim serve` processes (--instance b1, b2, b3, --no-root-session) behind Debian's nginx
with the project's example config for them (docker/nginx/hstsim-sessions.conf: only its ports,
its certificate paths and its upstream ports substituted), TLS with a certificate made for this
run, mounted under /hstsim/.

Through the proxy: nine sessions created, spread over the processes (b1 runs with
--max-sessions 2, so nginx must move the creations it refuses with 429 to the others); for each
session, a steering POST with its own step count, its state, its dashboard page, its WebSocket
(hello with its steps, a command acked) and its Foxglove endpoint (serverInfo.sessionId). Each is
checked against the process that holds it, asked directly on its own port (bypassing nginx):
that process has the session with exactly its steps, the others have no such session. A routing
that sent a session's requests anywhere else fails here: the other processes answer 404. Then
DELETE through the proxy ends a session on its own process; then b2 is stopped (SIGTERM): its
sessions answer 502 through the proxy, the others' still answer and can be steered, and new
sessions are still created (nginx moves on to a live process). Every process and nginx are
stopped at the end, whatever happened.

    nginx_sessions_test.py path/to/hstsim
"""
import asyncio
import http.client
import json
import os
import re
import secrets
import select
import subprocess
import sys
import tempfile
import time

import websockets

from nginx_proxy import NAME, REPO, NginxProxy
from nginx_proxy_test import call

EXAMPLE = REPO / "docker" / "nginx" / "hstsim-sessions.conf"
BASE = "/hstsim/"
# The example's backends: instance name -> the port its upstreams name.
EXAMPLE_PORTS = {"b1": 8081, "b2": 8082, "b3": 8083}
B1_CAP = 2          # b1's --max-sessions: the round robin reaches it more often than that
SESSIONS = 9
STOPPED = "b2"
# The operator's token of every backend, so that the test can list each one's sessions directly.
OPERATOR = secrets.token_hex(16)


class Backend:
    def __init__(self, binary, name, extra=()):
        self.name = name
        self.log = tempfile.TemporaryFile(mode="w+")  # stderr: a file, so that it never blocks the server
        self.proc = subprocess.Popen(
            [binary, "serve", "--port", "0", "--instance", name, "--no-root-session", "--base-path", BASE,
             "--allow-host", NAME, "--scenario", "paper-case2", *extra],
            stdout=subprocess.PIPE, stderr=self.log, text=True, env=dict(os.environ, HSTSIM_TOKEN=OPERATOR))
        ready, _, _ = select.select([self.proc.stdout], [], [], 20)
        line = self.proc.stdout.readline() if ready else ""
        m = re.search(r"http://127\.0\.0\.1:(\d+)/hstsim/ .*no root session", line)
        if not m:
            self.stop()
            raise AssertionError(f"{name}: no address under /hstsim/ (no root session) in {line!r}: {self.stderr()}")
        self.port = int(m.group(1))

    def stop(self):
        """SIGTERM, then the exit status (hstsim's clean shutdown is 0)."""
        if self.proc.poll() is None:
            self.proc.terminate()
        try:
            return self.proc.wait(20)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            return self.proc.wait()

    def stderr(self):
        self.log.seek(0)
        return self.log.read()[-4000:]

    def request(self, method, path, body=None, token=None):
        """This process on its own port, bypassing nginx: (status, parsed JSON or None)."""
        c = http.client.HTTPConnection("127.0.0.1", self.port, timeout=20)
        try:
            h = {"Content-Type": "application/json"} if body is not None else {}
            if token:
                h["Authorization"] = f"Bearer {token}"
            c.request(method, path, body=None if body is None else json.dumps(body), headers=h)
            r = c.getresponse()
            data = r.read()
            try:
                return r.status, json.loads(data)
            except ValueError:
                return r.status, None
        finally:
            c.close()

    def sessions(self):
        status, body = self.request("GET", BASE + "api/sessions", token=OPERATOR)
        assert status == 200, (self.name, status, body)
        return body


def instance_of(sid):
    m = re.fullmatch(r"([a-z0-9-]+)-[0-9a-f]{32}", sid)
    assert m, f"not an instance's session id: {sid!r}"
    return m.group(1)


def proxied(proxy, method, path, body=None, token=None):
    h = {"Authorization": f"Bearer {token}"} if token else {}
    status, headers, data = call(proxy, method, path, body, h)
    try:
        return status, json.loads(data)
    except ValueError:
        return status, data


def create(proxy):
    status, body = proxied(proxy, "POST", BASE + "api/sessions")
    assert status == 201, f"POST {BASE}api/sessions through the proxy: {status} {body}"
    assert body["links"]["api"] == f"{BASE}s/{body['id']}/api/", body["links"]
    return body


def check_held(backends, sid, steps):
    """The session's own process holds it with exactly `steps`; no other process has it."""
    owner = instance_of(sid)
    for name, b in backends.items():
        status, body = b.request("GET", f"{BASE}s/{sid}/api/state")
        if name == owner:
            assert status == 200, f"{name}, asked directly, does not hold its session {sid}: {status} {body}"
            assert body["steps"] == steps, (f"{sid} on {name}, asked directly: {body['steps']} steps, expected "
                                            f"{steps}: the proxy sent its commands elsewhere")
        else:
            assert status == 404, f"{name} answers for {sid}, which is {owner}'s: {status}"


def ws_uri(proxy, sid, endpoint, token=None):
    return f"wss://{NAME}:{proxy.https_port}{BASE}s/{sid}/{endpoint}" + (f"?token={token}" if token else "")


def where(proxy):
    # Connect to 127.0.0.1, but as hstsim.example.org: SNI, certificate name and Host.
    return dict(host="127.0.0.1", port=proxy.https_port, ssl=proxy.context(), server_hostname=NAME,
                open_timeout=10, close_timeout=5)


async def check_streams(proxy, sid, token, steps, more):
    """/ws through the proxy: the hello is this session's (its steps), a step command is acked.
    /foxglove through the proxy: serverInfo names this session."""
    async with websockets.connect(ws_uri(proxy, sid, "ws", token), max_size=None, **where(proxy)) as ws:
        hello = json.loads(await asyncio.wait_for(ws.recv(), 10))
        assert hello["type"] == "hello", hello["type"]
        assert hello["state"]["steps"] == steps, f"{sid}: /ws hello with {hello['state']['steps']} steps, expected {steps}"
        await ws.send(json.dumps({"type": "command", "id": "m1", "op": "control", "action": "step", "steps": more}))
        deadline = time.time() + 10
        while True:
            assert time.time() < deadline, f"{sid}: no answer to the step command over /ws"
            msg = await asyncio.wait_for(ws.recv(), 10)
            if isinstance(msg, str) and json.loads(msg).get("id") == "m1":
                assert json.loads(msg)["type"] == "ack", msg
                break
    async with websockets.connect(ws_uri(proxy, sid, "foxglove"), subprotocols=["foxglove.sdk.v1"],
                                  max_size=None, **where(proxy)) as fox:
        assert fox.subprotocol == "foxglove.sdk.v1", fox.subprotocol
        info = json.loads(await asyncio.wait_for(fox.recv(), 10))
        assert info["op"] == "serverInfo", info
        assert info["sessionId"] == sid, f"Foxglove at {sid} through the proxy: serverInfo.sessionId {info['sessionId']}"


async def refused_stream(proxy, sid, endpoint, **kw):
    try:
        async with websockets.connect(ws_uri(proxy, sid, endpoint), **kw, **where(proxy)):
            raise AssertionError(f"{endpoint} of {sid} opened, but its process is stopped")
    except websockets.exceptions.InvalidStatusCode as e:
        return e.status_code


def run(backends, proxy):
    # Requests without a session: any process answers, the page at the mount, nginx's redirect to it.
    for _ in range(3):
        status, h, page = call(proxy, "GET", BASE)
        assert status == 200 and b"<title>hstsim dashboard</title>" in page, (status, page[:200])
        status, body = proxied(proxy, "GET", BASE + "api/health")
        assert status == 200 and body["status"] == "ok", (status, body)
    status, h, _ = call(proxy, "GET", "/hstsim")
    assert status == 301 and h["location"].endswith("/hstsim/"), (status, h)

    # Nine sessions, all created although b1 refuses beyond its cap: nginx moved those on.
    created = [create(proxy) for _ in range(SESSIONS)]
    by_instance = {}
    for s in created:
        by_instance.setdefault(instance_of(s["id"]), []).append(s["id"])
    print("sessions per process:", {k: len(v) for k, v in sorted(by_instance.items())})
    assert set(by_instance) == set(backends), f"not spread over every process: {by_instance.keys()}"
    for name, b in backends.items():
        listed = b.sessions()
        assert sorted(s["id"] for s in listed["sessions"]) == sorted(by_instance[name]), (name, listed)
    b1 = backends["b1"].sessions()
    assert len(b1["sessions"]) == B1_CAP and b1["refused"] >= 1, (
        f"b1 (--max-sessions {B1_CAP}) was never asked beyond its cap, or kept more: {b1}")
    print(f"ok: {SESSIONS} sessions created through nginx; b1 refused {b1['refused']} beyond its cap "
          "and nginx created them elsewhere")

    # Each session with its own step count: steered, read and streamed through the proxy, checked
    # on its own process directly.
    steps = {}
    for i, s in enumerate(created):
        sid, token, n = s["id"], s["token"], 1000 + 37 * i
        status, body = proxied(proxy, "POST", f"{BASE}s/{sid}/api/control", {"action": "step", "steps": n}, token)
        assert status == 200, (f"steering {sid} through the proxy: {status} {body} (404: it reached a process "
                               "that does not hold it)")
        status, body = proxied(proxy, "GET", f"{BASE}s/{sid}/api/state")
        assert status == 200 and body["steps"] == n, (sid, status, body)
        check_held(backends, sid, n)
        status, h, page = call(proxy, "GET", f"{BASE}s/{sid}/")
        assert status == 200 and b"<title>hstsim dashboard</title>" in page, (sid, status)
        status, h, _ = call(proxy, "GET", f"{BASE}s/{sid}?from=link")  # only its process knows the id
        assert status == 308 and h["location"] == f"{BASE}s/{sid}/?from=link", (sid, status, h)
        more = 3 + i
        asyncio.run(check_streams(proxy, sid, token, n, more))
        steps[sid] = n + more
        check_held(backends, sid, steps[sid])
    print("ok: every session's REST, page, /ws (hello, command) and /foxglove on its own process")

    # DELETE through the proxy ends a session on its own process, and only that one.
    for name in backends:
        sid = by_instance[name][-1]
        token = next(s["token"] for s in created if s["id"] == sid)
        status, body = proxied(proxy, "DELETE", f"{BASE}api/sessions/{sid}", token=token)
        assert status == 200, f"DELETE {sid} through the proxy: {status} {body}"
        assert backends[name].request("GET", f"{BASE}s/{sid}/api/state")[0] == 404, f"{sid} still on {name}"
        del steps[sid]
        by_instance[name].pop()
    for sid, n in steps.items():
        check_held(backends, sid, n)
    print("ok: DELETE through the proxy ended each session on its own process")

    # One process stops: its sessions are gone, the others' go on, new sessions go elsewhere.
    stopped = backends[STOPPED]
    code = stopped.stop()
    assert code == 0, f"{STOPPED} exited {code} on SIGTERM: {stopped.stderr()}"
    live = {k: v for k, v in backends.items() if k != STOPPED}
    for sid in by_instance[STOPPED]:
        status, body = proxied(proxy, "GET", f"{BASE}s/{sid}/api/state")
        assert status in (502, 503) and "does not answer" in body["error"]["message"], (sid, status, body)
        token = next(s["token"] for s in created if s["id"] == sid)
        status, body = proxied(proxy, "POST", f"{BASE}s/{sid}/api/control", {"action": "step", "steps": 1}, token)
        assert status in (502, 503), (sid, status, body)
        for endpoint, kw in (("ws", {}), ("foxglove", {"subprotocols": ["foxglove.sdk.v1"]})):
            code = asyncio.run(refused_stream(proxy, sid, endpoint, **kw))
            assert code in (502, 503), (sid, endpoint, code)
    for sid, n in steps.items():
        if instance_of(sid) == STOPPED:
            continue
        token = next(s["token"] for s in created if s["id"] == sid)
        status, body = proxied(proxy, "POST", f"{BASE}s/{sid}/api/control", {"action": "step", "steps": 1}, token)
        assert status == 200, (f"{sid} on a live process, after {STOPPED} stopped: {status} {body}")
        steps[sid] = n + 1
        status, body = proxied(proxy, "GET", f"{BASE}s/{sid}/api/state")
        assert status == 200 and body["steps"] == n + 1, (sid, status, body)
        check_held(live, sid, n + 1)
    fresh = [create(proxy) for _ in range(4)]
    for s in fresh:
        assert instance_of(s["id"]) in live, f"a new session on the stopped process: {s['id']}"
        status, body = proxied(proxy, "POST", f"{BASE}s/{s['id']}/api/control", {"action": "step", "steps": 5},
                               s["token"])
        assert status == 200, (s["id"], status, body)
        check_held(live, s["id"], 5)
    # nginx did try the stopped process for some of them, and moved on.
    assert f'upstream: "http://127.0.0.1:{stopped.port}{BASE}api/sessions"' in proxy.error_log(), \
        "nginx never tried the stopped process for a new session: the retry was not exercised"
    print(f"ok: {STOPPED} stopped: its sessions answer 502, the others answer and steer, "
          "new sessions are created on the live processes")


def main(binary):
    backends = {}
    proxy = None
    try:
        for name in EXAMPLE_PORTS:
            backends[name] = Backend(binary, name, ["--max-sessions", str(B1_CAP)] if name == "b1" else [])
        proxy = NginxProxy({EXAMPLE_PORTS[k]: b.port for k, b in backends.items()}, example=EXAMPLE,
                           upstream_count=2)  # each process: its own upstream and the shared one
        proxy.start()
        try:
            run(backends, proxy)
        except BaseException:
            print(f"nginx error log:\n{proxy.error_log()[-4000:]}", file=sys.stderr)
            raise
        for name, b in backends.items():
            code = b.stop()
            assert code == 0, f"{name} exited {code}: {b.stderr()}"
    except BaseException:
        for name, b in backends.items():
            b.stop()
            print(f"{name} (port {b.port}) exited {b.proc.returncode}; its stderr:\n{b.stderr()}", file=sys.stderr)
        raise
    finally:
        for b in backends.values():
            b.stop()
        if proxy:
            proxy.stop()


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
