#!/usr/bin/env python3
"""hstsim serve --controllers DIR against the real binary over real sockets: the start-up
refusals (no directory, no library in it, a library that is no plugin or speaks another ABI),
GET /api/controllers and its schema, sessions and comparisons naming a law by name (also serve --compare plugin:NAME), a library
path sent by a client refused, a plugin's declared parameter changed live over REST and Foxglove
(the law's command follows it), a change its set_param refuses leaving everything as it was, and
hstsim run applying a scenario's params as the server does.
Run: served_plugins_test.py HSTSIM PID.so TUNABLE.so WRONG_ABI.so NO_ENTRY.so"""
import asyncio
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import urllib.error
import urllib.request

import jsonschema
import websockets


def start(binary, *args):
    proc = subprocess.Popen([binary, "serve", "--port", "0", "--scenario", "paper-case2", *args],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    m = re.search(r"http://127\.0\.0\.1:(\d+)/", proc.stdout.readline())
    if not m:
        proc.kill()
        raise AssertionError("the server did not start: " + proc.stderr.read())
    return proc, int(m.group(1))


def refused_at_start(binary, *args):
    """The exit status and stderr of a serve that must not start."""
    r = subprocess.run([binary, "serve", "--port", "0", *args], capture_output=True, text=True, timeout=30)
    return r.returncode, r.stderr


class Client:
    def __init__(self, port):
        self.base = f"http://127.0.0.1:{port}"
        self.tokens = {}  # a created session's token, by its path prefix

    def call(self, method, target, body=None):
        data = None if body is None else json.dumps(body).encode()
        headers = {"Content-Type": "application/json"} if body is not None else {}
        for prefix, token in self.tokens.items():
            if target.startswith(prefix + "/"):
                headers["Authorization"] = "Bearer " + token
        req = urllib.request.Request(self.base + target, data=data, headers=headers, method=method)
        try:
            with urllib.request.urlopen(req, timeout=20) as r:
                return r.status, json.loads(r.read())
        except urllib.error.HTTPError as e:
            return e.code, json.loads(e.read())

    def get(self, target):
        status, body = self.call("GET", target)
        assert status == 200, (target, status, body)
        return body


def validate(doc, name, instance):
    schema = {"$ref": f"#/components/schemas/{name}", "components": doc["components"]}
    jsonschema.Draft202012Validator(schema).validate(instance)


def check_start_up_refusals(binary, pid, tunable, wrong_abi, no_entry, tmp):
    status, err = refused_at_start(binary, "--controllers", os.path.join(tmp, "missing"))
    assert status == 2 and "--controllers" in err and "is not a directory" in err, (status, err)
    empty = os.path.join(tmp, "empty")
    os.mkdir(empty)
    status, err = refused_at_start(binary, "--controllers", empty)
    assert status == 2 and "holds no plugin library" in err, (status, err)
    for bad, why in ((wrong_abi, "speaks plugin ABI version"), (no_entry, "exports no hstsim_controller_v1")):
        d = tempfile.mkdtemp(dir=tmp)
        shutil.copy(pid, d)
        shutil.copy(bad, d)
        status, err = refused_at_start(binary, "--controllers", d)
        assert status == 2, (status, err)
        assert os.path.basename(bad) in err and why in err, err
    # Two libraries declaring one name.
    d = tempfile.mkdtemp(dir=tmp)
    shutil.copy(pid, os.path.join(d, "libpid.so"))
    shutil.copy(pid, os.path.join(d, "libpid_again.so"))
    status, err = refused_at_start(binary, "--controllers", d)
    assert status == 2 and "both declare the law \"pid\"" in err, (status, err)


def check_without_controllers(binary, pid):
    proc, port = start(binary)
    try:
        c = Client(port)
        assert c.get("/api/controllers") == {"controllers": []}
        assert "plugin" not in c.get("/api/meta")["enums"]["session_controller_kind"]
        status, body = c.call("POST", "/api/sessions", {"controller": {"kind": "plugin", "plugin": {"name": "pid"}}})
        assert status == 400 and body["error"]["field"] == "controller.plugin.name", body
        assert "without any" in body["error"]["message"], body
        status, body = c.call("POST", "/api/sessions", {"controller": {"kind": "plugin", "plugin": {"library": pid}}})
        assert status == 400 and body["error"]["field"] == "controller.plugin.library", body
    finally:
        proc.terminate()
        proc.wait(timeout=10)


async def foxglove(port, sid, token, gain):
    uri = f"ws://127.0.0.1:{port}/s/{sid}/foxglove?token={token}"
    async with websockets.connect(uri, subprotocols=["foxglove.websocket.v1"]) as ws:
        await ws.recv()  # serverInfo

        async def answer(kind):
            while True:
                frame = await ws.recv()
                if isinstance(frame, bytes):
                    continue  # a binary message (channel data), not an answer
                m = json.loads(frame)
                if m.get("op") == kind:
                    return m

        await ws.send(json.dumps({"op": "getParameters", "parameterNames": [gain], "id": "a"}))
        listed = await answer("parameterValues")
        await ws.send(json.dumps({"op": "setParameters", "parameters": [{"name": gain, "value": 55.0}], "id": "b"}))
        changed = await answer("parameterValues")
        await ws.send(json.dumps({"op": "setParameters", "parameters": [{"name": gain, "value": 666.0}], "id": "c"}))
        refusal = await answer("status")
        return listed, changed, refusal


def check_served(binary, pid, tunable, tmp):
    d = os.path.join(tmp, "served")
    os.mkdir(d)
    shutil.copy(pid, d)
    shutil.copy(tunable, d)
    with open(os.path.join(d, "README.txt"), "w") as f:
        f.write("not a library: ignored")
    proc, port = start(binary, "--controllers", d)
    try:
        c = Client(port)
        doc = c.get("/api/openapi.json")
        listed = c.get("/api/controllers")
        validate(doc, "Controllers", listed)
        by_name = {law["name"]: law for law in listed["controllers"]}
        assert sorted(by_name) == ["pid", "tunable"], listed
        assert by_name["pid"]["form"] == "continuous" and by_name["pid"]["command"] == "total_force"
        assert by_name["pid"]["states"] == 1
        assert [p["name"] for p in by_name["pid"]["params"]] == ["kp", "ki", "kd"]
        assert by_name["tunable"] == {"name": "tunable", "form": "discrete", "command": "per_motor", "states": 0,
                                      "params": [{"name": "force", "gain": "plugin.tunable.force", "default": 10.0,
                                                  "minimum": 0.0, "maximum": 1000.0}]}, by_name["tunable"]
        meta = c.get("/api/meta")
        validate(doc, "Meta", meta)
        assert "plugin" in meta["enums"]["session_controller_kind"], meta["enums"]
        schema = c.get("/api/gains/schema")
        validate(doc, "GainSchema", schema)
        entry = [g for g in schema["gains"] if g["name"] == "plugin.tunable.force"]
        assert entry and entry[0]["minimum"] == 0 and entry[0]["maximum"] == 1000 and entry[0]["plugin"] == "tunable"

        # A path sent by a client: refused, naming the field, with the way in.
        status, body = c.call("POST", "/api/sessions", {"controller": {"kind": "plugin", "plugin": {"library": pid}}})
        assert status == 400 and body["error"]["field"] == "controller.plugin.library", body
        assert "plugin.name" in body["error"]["message"], body
        status, body = c.call("POST", "/api/sessions", {"controller": {"kind": "plugin", "plugin": {"name": "nope"}}})
        assert status == 400 and body["error"]["field"] == "controller.plugin.name" and "pid, tunable" in body["error"]["message"], body
        status, body = c.call("POST", "/api/sessions", {"controller": {"kind": "plugin",
                                                                       "plugin": {"name": "tunable", "params": {"force": 5000}}}})
        assert status == 400 and body["error"]["field"] == "controller.plugin.params.force", body

        # A session on the law, its initial parameter from the scenario.
        status, made = c.call("POST", "/api/sessions", {"controller": {"kind": "plugin",
                                                                       "plugin": {"name": "tunable", "params": {"force": 20}}}})
        assert status == 201, made
        sid = made["id"]
        s = f"/s/{sid}"
        c.tokens[s] = made["token"]
        assert c.call("POST", s + "/api/control", {"action": "pause"})[0] == 200
        gains = c.get(s + "/api/gains")
        validate(doc, "Gains", gains)
        assert gains["plugin.tunable.force"] == 20, gains
        assert c.call("POST", s + "/api/control", {"action": "step", "steps": 5})[0] == 200
        assert c.get(s + "/api/state")["sample"]["nu0"] == 20

        # A live change reaches the law: its command follows from the next step.
        status, body = c.call("POST", s + "/api/gains", {"plugin.tunable.force": 42.5})
        assert status == 200, body
        assert body["gains"]["plugin.tunable.force"] == 42.5, body
        assert c.call("POST", s + "/api/control", {"action": "step", "steps": 3})[0] == 200
        assert c.get(s + "/api/state")["sample"]["nu0"] == 42.5

        # Refusals change nothing: out of the declared range, refused by set_param, not declared.
        before = c.get(s + "/api/state")
        for change, field, words in (({"plugin.tunable.force": 1001}, "plugin.tunable.force", "must be within 0 .. 1000"),
                                     ({"plugin.tunable.force": 666, "r2": 3}, "plugin.tunable.force", "refused by the law \"tunable\""),
                                     ({"plugin.tunable.gain": 1}, "plugin.tunable.gain", "is no parameter")):
            status, body = c.call("POST", s + "/api/gains", change)
            assert status == 400 and body["error"]["field"] == field and words in body["error"]["message"], body
            assert c.get(s + "/api/gains") == before["gains"]
        assert c.call("POST", s + "/api/control", {"action": "step", "steps": 3})[0] == 200
        assert c.get(s + "/api/state")["sample"]["nu0"] == 42.5

        # Foxglove: the parameter listed, set, and a refusal reported.
        listed, changed, refusal = asyncio.run(foxglove(port, sid, made["token"], "plugin.tunable.force"))
        assert listed["parameters"] == [{"name": "plugin.tunable.force", "value": 42.5, "type": "float64"}] or \
            listed["parameters"][0]["value"] == 42.5, listed
        assert changed["parameters"][0]["value"] == 55.0, changed
        assert "refused by the law" in refusal["message"], refusal
        assert c.get(s + "/api/gains")["plugin.tunable.force"] == 55.0

        # A comparison with the law by name: each run takes its own part of a change.
        status, made = c.call("POST", "/api/sessions", {"preset": "paper-case2", "compare": [
            "adaptive", {"name": "mine", "kind": "plugin", "plugin": {"name": "pid", "params": {"kp": 5e5}}}]})
        assert status == 201, made
        cs = f"/s/{made['id']}"
        c.tokens[cs] = made["token"]
        state = c.get(cs + "/api/state")
        assert [r["name"] for r in state["runs"]] == ["adaptive", "mine"], state["runs"]
        status, body = c.call("POST", cs + "/api/gains", {"plugin.pid.kp": 6e5})
        assert status == 200, body

        # Two runs of one law that disagree: the second's set_param refuses 7, so neither takes
        # it (the first, which took it, gets its value back) and both go on as they were.
        status, made = c.call("POST", "/api/sessions", {"preset": "paper-case2", "compare": [
            {"name": "a", "kind": "plugin", "plugin": {"name": "tunable"}},
            {"name": "b", "kind": "plugin", "plugin": {"name": "tunable", "config": {"refuse": 7}}}]})
        assert status == 201, made
        ts = f"/s/{made['id']}"
        c.tokens[ts] = made["token"]
        assert c.call("POST", ts + "/api/control", {"action": "pause"})[0] == 200
        status, body = c.call("POST", ts + "/api/gains", {"plugin.tunable.force": 7})
        assert status == 400 and body["error"]["field"] == "plugin.tunable.force", body
        assert "refused by the law" in body["error"]["message"], body
        assert c.get(ts + "/api/gains")["plugin.tunable.force"] == 10, c.get(ts + "/api/gains")
        assert c.call("POST", ts + "/api/control", {"action": "step", "steps": 3})[0] == 200
        assert [r["sample"]["nu0"] for r in c.get(ts + "/api/state")["runs"]] == [10, 10]
        status, body = c.call("POST", ts + "/api/gains", {"plugin.tunable.force": 8})
        assert status == 200, body
        assert c.call("POST", ts + "/api/control", {"action": "step", "steps": 3})[0] == 200
        assert [r["sample"]["nu0"] for r in c.get(ts + "/api/state")["runs"]] == [8, 8]
    finally:
        proc.terminate()
        proc.wait(timeout=10)


def check_compare_at_start(binary, pid, tmp):
    """serve --compare takes plugin:NAME, a law of --controllers by its name, beside the kinds;
    a name it did not load, or no --controllers, is refused at start naming the field."""
    d = os.path.join(tmp, "compare")
    os.mkdir(d)
    shutil.copy(pid, d)
    proc, port = start(binary, "--controllers", d, "--compare", "adaptive,plugin:pid")
    try:
        c = Client(port)
        state = c.get("/api/state")
        assert [r["name"] for r in state["runs"]] == ["adaptive", "pid"], state["runs"]
        assert c.call("POST", "/api/control", {"action": "step", "steps": 10})[0] == 200
        state = c.get("/api/state")
        assert [(r["controller"], r["status"], r["steps"]) for r in state["runs"]] == [("adaptive", "ok", 10), ("plugin", "ok", 10)], state["runs"]
        status, body = c.call("POST", "/api/gains", {"plugin.pid.kp": 5e5})  # the compared law's parameter
        assert status == 200, body
    finally:
        proc.terminate()
        proc.wait(timeout=10)
    code, err = refused_at_start(binary, "--controllers", d, "--compare", "adaptive,plugin:nope")
    assert code == 2 and "--compare: controller.plugin.name" in err and "pid" in err, err
    code, err = refused_at_start(binary, "--compare", "adaptive,plugin:pid")
    assert code == 2 and "--compare: controller.plugin.name" in err and "without any" in err, err


def check_run_agrees(binary, tunable, tmp):
    """hstsim run applies a scenario's params as the server does, and refuses a law by name."""
    sc = os.path.join(tmp, "tunable.json")
    with open(sc, "w") as f:
        json.dump({"duration": 0.05, "controller": {"kind": "plugin",
                                                     "plugin": {"library": tunable, "params": {"force": 20}}}}, f)
    out = os.path.join(tmp, "run")
    r = subprocess.run([binary, "run", "--scenario", sc, "--out", out], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    with open(os.path.join(out, "trace.csv")) as f:
        rows = [line.rstrip("\n").split(",") for line in f if not line.startswith("#")]
    col = rows[0].index("nu0")
    assert {float(row[col]) for row in rows[1:]} == {20.0}, rows[:3]
    with open(sc, "w") as f:
        json.dump({"controller": {"kind": "plugin", "plugin": {"name": "tunable"}}}, f)
    r = subprocess.run([binary, "run", "--scenario", sc, "--out", out + "2"], capture_output=True, text=True, timeout=60)
    assert r.returncode == 2 and "controller.plugin.name" in r.stderr and "plugin.library" in r.stderr, r.stderr


def main(binary, pid, tunable, wrong_abi, no_entry):
    tmp = tempfile.mkdtemp(prefix="hstsim_served_plugins_")
    try:
        check_start_up_refusals(binary, pid, tunable, wrong_abi, no_entry, tmp)
        check_without_controllers(binary, pid)
        check_served(binary, pid, tunable, tmp)
        check_compare_at_start(binary, pid, tmp)
        check_run_agrees(binary, tunable, tmp)
    finally:
        shutil.rmtree(tmp)
    print("ok")


if __name__ == "__main__":
    main(*sys.argv[1:6])
