#!/usr/bin/env python3
"""hstsim behind Debian's nginx with the project's example config (docker/nginx/hstsim.conf), TLS
with a certificate made for this run, hstsim mounted under /hstsim/: REST over https (the
certificate checked against the run's CA), the redirects, the page and its relative URLs, the
Host and Origin rules through the proxy, a body over the limit, the snapshot and the trace equal
to what hstsim answers directly, and the WebSocket over wss with Debian's python3-websockets.
Twice: with the config's `proxy_set_header Host $host`, and with `$http_host`.

    nginx_proxy_test.py path/to/hstsim
"""
import asyncio
import http.client
import json
import re
import socket
import struct
import subprocess
import sys
import time
import urllib.request

import websockets

from nginx_proxy import NAME, NginxProxy

BASE = "/hstsim/"


class ProxyClient(http.client.HTTPSConnection):
    """https://hstsim.example.org:PORT as a browser would reach it (SNI, certificate name, Host),
    with the name resolved to 127.0.0.1 here rather than by DNS."""

    def __init__(self, proxy, timeout=30):
        super().__init__(NAME, proxy.https_port, context=proxy.context(), timeout=timeout)

    def connect(self):
        sock = socket.create_connection(("127.0.0.1", self.port), self.timeout)
        self.sock = self._context.wrap_socket(sock, server_hostname=self.host)


def call(proxy, method, path, body=None, headers=None):
    c = ProxyClient(proxy)
    try:
        data = body if isinstance(body, (bytes, type(None))) else json.dumps(body).encode()
        h = dict(headers or {})
        if data is not None:
            h.setdefault("Content-Type", "application/json")
        c.request(method, path, body=data, headers=h)
        r = c.getresponse()
        return r.status, dict((k.lower(), v) for k, v in r.getheaders()), r.read()
    finally:
        c.close()


def direct(port, path, body=None):
    req = urllib.request.Request(f"http://127.0.0.1:{port}{path}",
                                 data=None if body is None else json.dumps(body).encode(),
                                 headers={"Content-Type": "application/json"})
    with urllib.request.urlopen(req, timeout=30) as r:
        return r.read()


def check_rest(proxy, port):
    origin = proxy.origin()
    status, _, body = call(proxy, "GET", BASE + "api/health")
    assert status == 200 and json.loads(body)["status"] == "ok", (status, body)

    # The bare prefix: nginx's own redirect to the mount; the page at the mount.
    status, h, _ = call(proxy, "GET", "/hstsim")
    assert status == 301 and h["location"].endswith("/hstsim/"), (status, h)
    status, h, page = call(proxy, "GET", BASE)
    assert status == 200 and b"<title>hstsim dashboard</title>" in page, (status, page[:200])
    assert "default-src 'self'" in h["content-security-policy"], h
    # Every URL the page names is relative, and each one loads through the mount.
    urls = re.findall(rb'(?:src|href)="([^"]+)"', page)
    assert len(urls) >= 5, urls
    for u in urls:
        u = u.decode().replace("&amp;", "&")
        assert not u.startswith("/") and "://" not in u, f"the page names {u}: not relative to its mount"
        if "download" in u or u.startswith("api/"):
            continue
        status, _, asset = call(proxy, "GET", BASE + u)
        assert status == 200 and len(asset) > 100, (u, status)

    # Plain HTTP goes to https.
    c = http.client.HTTPConnection("127.0.0.1", proxy.http_port, timeout=10)
    c.request("GET", BASE, headers={"Host": NAME})
    r = c.getresponse()
    assert r.status == 301 and r.getheader("Location") == f"https://{NAME}{BASE}", (r.status, r.getheader("Location"))
    c.close()

    # A command from the page's own origin passes; from another site it is refused and changes nothing.
    status, _, body = call(proxy, "POST", BASE + "api/speed", {"factor": 50}, {"Origin": origin})
    assert status == 200, (status, body)
    status, _, body = call(proxy, "POST", BASE + "api/speed", {"factor": 7}, {"Origin": "https://evil.example"})
    assert status == 403 and json.loads(body)["error"]["field"] == "Origin", (status, body)
    status, _, body = call(proxy, "GET", BASE + "api/state")
    assert json.loads(body)["speed"] == 50, body

    # DNS rebinding still fails through the proxy: nginx passes the name on, hstsim refuses it.
    status, _, body = call(proxy, "GET", BASE + "api/state", headers={"Host": "rebind.example"})
    assert status == 403 and json.loads(body)["error"]["field"] == "Host", (status, body)

    # A body over hstsim's 1 MiB: hstsim's own JSON answer, not an nginx page.
    status, _, body = call(proxy, "POST", BASE + "api/scenario", b"{" + b" " * (1536 * 1024) + b"}",
                           {"Origin": origin, "Content-Type": "application/json"})
    assert status == 413 and "1 MiB" in json.loads(body)["error"]["message"], (status, body[:200])

    # The OpenAPI document names the mount as its server.
    status, _, body = call(proxy, "GET", BASE + "api/openapi.json")
    assert status == 200 and json.loads(body)["servers"][0]["url"] == "/hstsim", json.loads(body).get("servers")

    # The same bytes as hstsim answers directly: a trace, and a snapshot of the same state.
    status, _, body = call(proxy, "POST", BASE + "api/control", {"action": "step", "steps": 60000}, {"Origin": origin})
    assert status == 200, (status, body)
    status, h, csv = call(proxy, "GET", BASE + "api/trace?format=csv&from=0&to=60")
    assert status == 200 and csv.startswith(b"t,x,v,") and csv.count(b"\n") > 500, (status, csv[:100])
    assert csv == direct(port, BASE + "api/trace?format=csv&from=0&to=60")
    status, h, png = call(proxy, "GET", BASE + "api/snapshot.png?width=640&height=360")
    assert status == 200 and h["content-type"] == "image/png", (status, h)
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and struct.unpack(">II", png[16:24]) == (640, 360), png[:24]
    assert png == direct(port, BASE + "api/snapshot.png?width=640&height=360"), "the proxy changed the PNG"


async def check_websocket(proxy):
    uri = f"wss://{NAME}:{proxy.https_port}{BASE}ws"
    # Connect to 127.0.0.1, but as hstsim.example.org: SNI, certificate name and Host.
    where = dict(host="127.0.0.1", port=proxy.https_port, ssl=proxy.context(), server_hostname=NAME)
    async with websockets.connect(uri, origin=proxy.origin(), max_size=None, **where) as ws:
        hello = json.loads(await ws.recv())
        assert hello["type"] == "hello" and hello["state"]["scenario"] == "paper-case2", hello["type"]
        history = json.loads(await ws.recv())
        assert history["type"] == "history" and len(history["runs"][0]["t"]) > 100, history["type"]
        await ws.send(json.dumps({"type": "command", "id": "w1", "op": "speed", "factor": 20}))
        await ws.send(json.dumps({"type": "command", "id": "w2", "op": "control", "action": "start"}))
        acks, seqs = set(), []
        deadline = time.time() + 15
        while time.time() < deadline and not (acks == {"w1", "w2"} and len(seqs) >= 20):
            msg = json.loads(await asyncio.wait_for(ws.recv(), 5))
            if msg["type"] == "ack":
                acks.add(msg["id"])
            elif msg["type"] == "error":
                raise AssertionError(msg)
            elif msg["type"] == "samples" and msg["state"]["running"]:
                seqs.append(msg["seq"])
        assert acks == {"w1", "w2"}, acks
        assert len(seqs) >= 20 and seqs == sorted(seqs), seqs
        await ws.send(json.dumps({"type": "command", "id": "w3", "op": "control", "action": "pause"}))
        while True:
            msg = json.loads(await asyncio.wait_for(ws.recv(), 5))
            if msg.get("id") == "w3":
                assert msg["type"] == "ack", msg
                break
    # A page of another site cannot open the stream through the proxy either.
    try:
        async with websockets.connect(uri, origin="https://evil.example", **where):
            raise AssertionError("a foreign Origin opened /ws")
    except websockets.exceptions.InvalidStatusCode as e:
        assert e.status_code == 403, e.status_code


def main(binary):
    server = subprocess.Popen([binary, "serve", "--port", "0", "--scenario", "paper-case2", "--base-path", BASE,
                               "--allow-host", NAME], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        line = server.stdout.readline()
        m = re.search(r"http://127\.0\.0\.1:(\d+)/hstsim/", line)
        assert m, f"no address under /hstsim/ in: {line!r} {server.stderr.read() if server.poll() is not None else ''}"
        port = int(m.group(1))
        for host_header in ("$host", "$http_host"):
            with NginxProxy(port, host_header) as proxy:
                try:
                    check_rest(proxy, port)
                    asyncio.run(check_websocket(proxy))
                except BaseException:
                    print(f"nginx error log ({host_header}):\n{proxy.error_log()[-3000:]}", file=sys.stderr)
                    raise
                print(f"ok: REST, redirects, page, Host/Origin, limits, snapshot, trace and wss through nginx "
                      f"(proxy_set_header Host {host_header})")
            # The next run starts from a paused server at a known speed.
            direct(port, BASE + "api/control", {"action": "reset"})
    except BaseException:
        # Whatever failed, the server's own account (a sanitizer report, a crash) says why.
        stop_server(server)
        print(f"hstsim serve exited {server.returncode}; its stderr:\n{server.stderr.read()[-6000:]}", file=sys.stderr)
        raise
    code = stop_server(server)
    assert code == 0, f"hstsim serve exited {code}: {server.stderr.read()}"


def stop_server(server):
    if server.poll() is None:
        server.terminate()
    try:
        return server.wait(15)
    except subprocess.TimeoutExpired:
        server.kill()
        return server.wait()


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
