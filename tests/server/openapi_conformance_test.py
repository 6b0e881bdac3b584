#!/usr/bin/env python3
"""The OpenAPI document against the real server: every documented call is made (with the
document's own example bodies), and every JSON answer, success or error, is validated against
the schema the document gives for that status, with Debian's python3-jsonschema. Objects are
checked strictly: a field the server sends that the document does not list fails, so the
document cannot fall behind the server. Run: openapi_conformance_test.py path/to/hstsim"""
import copy
import json
import re
import subprocess
import sys
import urllib.error
import urllib.request

import jsonschema


def strict(schema):
    """OpenAPI 3.1 schema objects are JSON Schema 2020-12; this drops the keywords that only
    describe (example, description, format) and makes objects that list their properties allow
    no others."""
    if isinstance(schema, list):
        return [strict(s) for s in schema]
    if not isinstance(schema, dict):
        return schema
    out = {}
    for key, value in schema.items():
        if key in ("example", "description", "format"):
            continue
        if key == "properties":
            out[key] = {name: strict(s) for name, s in value.items()}
        else:
            out[key] = strict(value)
    if "properties" in out and "additionalProperties" not in out:
        out["additionalProperties"] = False
    return out


def main(binary):
    proc = subprocess.Popen([binary, "serve", "--port", "0", "--scenario", "paper-case2"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        m = re.search(r"http://127\.0\.0\.1:(\d+)/", proc.stdout.readline())
        assert m, "the server did not say where it listens"
        base = f"http://127.0.0.1:{m.group(1)}"

        def call(method, target, body=None):
            data = None if body is None else json.dumps(body).encode()
            headers = {"Content-Type": "application/json"} if body is not None else {}
            req = urllib.request.Request(base + target, data=data, headers=headers, method=method)
            try:
                with urllib.request.urlopen(req, timeout=10) as r:
                    return r.status, r.headers.get("Content-Type", ""), r.read()
            except urllib.error.HTTPError as e:
                return e.code, e.headers.get("Content-Type", ""), e.read()

        status, _, raw = call("GET", "/api/openapi.json")
        assert status == 200
        doc = json.loads(raw)
        # References resolve inside the converted document.
        root = strict(copy.deepcopy(doc))
        resolver = jsonschema.RefResolver.from_schema(root)

        problems = []

        def validate(schema, value, what):
            v = jsonschema.Draft202012Validator(strict(schema), resolver=resolver)
            for e in v.iter_errors(value):
                path = "/".join(str(p) for p in e.absolute_path)
                problems.append(f"{what}: at '{path}': {e.message}")

        # A run worth describing: past t = 0, a fault of each kind, a gain change, events.
        assert call("POST", "/api/control", {"action": "step", "steps": 2000})[0] == 200
        assert call("POST", "/api/faults", {"motor": 4, "effectiveness": 0.5})[0] == 201
        assert call("POST", "/api/faults", {"motor": 5, "lock_in_place": True, "at": 50})[0] == 201
        assert call("POST", "/api/gains", {"r2": 2.5})[0] == 200

        checked = 0
        for path, item in doc["paths"].items():
            for method, op in item.items():
                target = path.replace("{id}", "1")
                body = None
                if "requestBody" in op:
                    body = op["requestBody"]["content"]["application/json"]["example"]
                status, ctype, raw = call(method.upper(), target, body)
                what = f"{method.upper()} {target} -> {status}"
                answer = op["responses"].get(str(status))
                assert answer is not None, f"{what}: status not documented"
                schema = answer.get("content", {}).get("application/json", {}).get("schema")
                if ctype.startswith("application/json") and schema is not None:
                    validate(schema, json.loads(raw), what)
                    checked += 1
        # Error answers of each kind, and of the protocol.
        bad = [("POST", "/api/gains", {"r2": -1}, 400),
               ("POST", "/api/scenario", {"dt": -1, "train": {"motors": 0}}, 400),
               ("DELETE", "/api/faults/99", None, 404),
               ("POST", "/api/faults", {"motor": 1, "at": 700}, 409),  # the preset fails motor 1 at 600 s
               ("GET", "/api/trace?format=xml", None, 400),
               ("PUT", "/api/state", None, 405)]
        for method, target, body, expected in bad:
            status, _, raw = call(method, target, body)
            assert status == expected, f"{method} {target}: {status}, expected {expected}: {raw[:200]}"
            validate({"$ref": "#/components/schemas/Error"}, json.loads(raw), f"{method} {target}")
            checked += 1
        # Every run in one trace answer (runs=all), without a comparison and with one.
        trace_schema = doc["paths"]["/api/trace"]["get"]["responses"]["200"]["content"]["application/json"]["schema"]
        for compare in (None, ["adaptive", "fixed_gain", "pid"]):
            if compare:
                assert call("POST", "/api/scenario", {"preset": "paper-case2", "compare": compare})[0] == 200
                assert call("POST", "/api/control", {"action": "step", "steps": 3000})[0] == 200
            status, _, raw = call("GET", "/api/trace?runs=all")
            assert status == 200, raw[:200]
            answer = json.loads(raw)
            assert [r["name"] for r in answer["runs"]] == (compare or [""]), answer.keys()
            validate(trace_schema, answer, f"GET /api/trace?runs=all ({'compare' if compare else 'single'})")
            checked += 1
        assert not problems, "the document and the server differ:\n  " + "\n  ".join(problems)
        assert checked >= 20, checked
        print(f"openapi conformance: {checked} answers valid against the document")
    finally:
        proc.kill()
        proc.wait()


if __name__ == "__main__":
    main(sys.argv[1])
