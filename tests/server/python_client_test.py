#!/usr/bin/env python3
"""An independent client for hstsim serve: Python's urllib for REST and Debian's
python3-websockets for /ws, against the real binary. Run: python_client_test.py path/to/hstsim"""
import asyncio
import json
import re
import signal
import subprocess
import sys
import time
import urllib.error
import urllib.request

import websockets


def main(binary):
    proc = subprocess.Popen([binary, "serve", "--port", "0", "--scenario", "paper-case2"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        line = proc.stdout.readline()
        m = re.search(r"http://127\.0\.0\.1:(\d+)/", line)
        assert m, f"no address in: {line!r}"
        port = int(m.group(1))
        base = f"http://127.0.0.1:{port}"

        def get(path):
            with urllib.request.urlopen(base + path, timeout=5) as r:
                return r.status, json.loads(r.read())

        def post(path, body):
            req = urllib.request.Request(base + path, data=json.dumps(body).encode(),
                                         headers={"Content-Type": "application/json"}, method="POST")
            try:
                with urllib.request.urlopen(req, timeout=5) as r:
                    return r.status, json.loads(r.read())
            except urllib.error.HTTPError as e:
                return e.code, json.loads(e.read())

        status, health = get("/api/health")
        assert status == 200 and health["status"] == "ok", health
        status, state = get("/api/state")
        assert state["scenario"] == "paper-case2" and state["running"] is False, state
        status, err = post("/api/gains", {"r2": -1})
        assert status == 400 and err["error"]["field"] == "r2", err
        status, ok = post("/api/gains", {"r2": 2.5})
        assert status == 200 and ok["gains"]["r2"] == 2.5, ok
        assert post("/api/speed", {"factor": 20})[0] == 200
        assert post("/api/control", {"action": "start"})[0] == 200

        async def ws_session():
            async with websockets.connect(f"ws://127.0.0.1:{port}/ws", max_size=None) as ws:
                hello = json.loads(await ws.recv())
                assert hello["type"] == "hello", hello
                history = json.loads(await ws.recv())
                assert history["type"] == "history", history["type"]
                await ws.send(json.dumps({"type": "command", "id": "py1", "op": "fault",
                                          "motor": 3, "force": [{"const": 2e5}]}))
                acked = healthy_15 = False
                batches = 0
                deadline = time.time() + 10
                while time.time() < deadline and not (acked and healthy_15 and batches > 10):
                    msg = json.loads(await asyncio.wait_for(ws.recv(), 5))
                    if msg["type"] == "ack" and msg["id"] == "py1":
                        acked = msg["fault_id"] == 4
                    elif msg["type"] == "samples":
                        batches += 1
                        healthy = msg["runs"][0]["healthy"]
                        healthy_15 |= bool(healthy) and healthy[-1] == 15
                    elif msg["type"] == "error":
                        raise AssertionError(msg)
                assert acked, "no ack for the fault command"
                assert healthy_15, "the stream never showed 15 healthy motors"
                assert batches > 10, batches
                await ws.send("{broken")
                while True:
                    msg = json.loads(await asyncio.wait_for(ws.recv(), 5))
                    if msg["type"] == "error":
                        assert "malformed JSON" in msg["error"]["message"], msg
                        break

        asyncio.run(ws_session())
        status, faults = get("/api/faults")
        assert any(f["id"] == 4 and f["motor"] == 3 and f["active"] for f in faults), faults

        # SIGTERM under load: max speed, ten clients reading; a clean exit, and each client
        # gets a close frame (1001, going away) rather than a dropped connection.
        assert post("/api/speed", {"factor": "max"})[0] == 200

        async def under_load():
            socks = [await websockets.connect(f"ws://127.0.0.1:{port}/ws", max_size=None) for _ in range(10)]

            async def read_until_closed(ws):
                try:
                    while True:
                        await asyncio.wait_for(ws.recv(), 10)
                except websockets.ConnectionClosed as closed:
                    return closed.rcvd.code if closed.rcvd else None

            readers = [asyncio.ensure_future(read_until_closed(ws)) for ws in socks]
            await asyncio.sleep(1.0)
            proc.send_signal(signal.SIGTERM)
            return await asyncio.gather(*readers)

        codes = asyncio.run(under_load())
        code = proc.wait(timeout=5)
        assert code == 0, f"exit status {code}: {proc.stderr.read()}"
        assert codes == [1001] * 10, f"close codes seen by the clients: {codes}"
        print("python client: REST, WebSocket, and SIGTERM under load ok")
    finally:
        if proc.poll() is None:
            proc.kill()


if __name__ == "__main__":
    main(sys.argv[1])
