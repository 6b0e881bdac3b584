#!/usr/bin/env python3
"""Debian's nginx in front of a running `hstsim serve`, with the project's own example config
(docker/nginx/hstsim.conf): only its ports, its certificate paths and its upstream port are
substituted, each exactly where the file has it. A certificate authority and a certificate for
hstsim.example.org (also localhost and 127.0.0.1) are made with openssl for each run. nginx runs
in the foreground as this process's child, with its pid, logs and temp files in a private folder.

As a module: `with NginxProxy(upstream_port) as proxy: ...` (proxy.https_port, proxy.ca_file,
proxy.spki, proxy.context()). Another example of the same form (docker/nginx/hstsim-sessions.conf,
several upstreams): `NginxProxy({8081: port1, 8082: port2}, example=..., upstream_count=2)`, each
`server 127.0.0.1:8081;` of the file replaced by the port given for it. As a program, for the
dashboard's browser test:

    nginx_proxy.py --upstream PORT [--host-header '$http_host']

prints one JSON line ({"https_port", "http_port", "name", "spki", "ca_file"}) once nginx answers,
and stops nginx when its standard input closes or it gets SIGTERM.
"""
import argparse
import json
import os
import pathlib
import re
import shutil
import signal
import socket
import ssl
import subprocess
import sys
import tempfile
import time

REPO = pathlib.Path(__file__).resolve().parents[2]
EXAMPLE = REPO / "docker" / "nginx" / "hstsim.conf"
NAME = "hstsim.example.org"  # the example's server name; clients map it to 127.0.0.1


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def run(*cmd, cwd):
    subprocess.run(cmd, cwd=cwd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)


def make_certificates(d):
    """A CA and a server certificate signed by it (P-256, two days), and the certificate's SPKI
    hash, the form Chromium's --ignore-certificate-errors-spki-list takes."""
    ec = ["-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:prime256v1", "-nodes"]
    run("openssl", "req", "-x509", *ec, "-keyout", "ca.key", "-out", "ca.pem", "-days", "2",
        "-subj", "/CN=hstsim proxy test CA", "-addext", "basicConstraints=critical,CA:TRUE",
        "-addext", "keyUsage=critical,keyCertSign,cRLSign", cwd=d)
    run("openssl", "req", *ec, "-keyout", "server.key", "-out", "server.csr", "-subj", f"/CN={NAME}", cwd=d)
    (d / "server.ext").write_text(
        f"subjectAltName=DNS:{NAME},DNS:localhost,IP:127.0.0.1\n"
        "basicConstraints=CA:FALSE\nkeyUsage=critical,digitalSignature\nextendedKeyUsage=serverAuth\n")
    run("openssl", "x509", "-req", "-in", "server.csr", "-CA", "ca.pem", "-CAkey", "ca.key",
        "-CAcreateserial", "-out", "server.pem", "-days", "2", "-extfile", "server.ext", cwd=d)
    pub = subprocess.run(["openssl", "x509", "-in", "server.pem", "-pubkey", "-noout"], cwd=d, check=True,
                         capture_output=True).stdout
    der = subprocess.run(["openssl", "pkey", "-pubin", "-outform", "der"], input=pub, check=True,
                         capture_output=True).stdout
    digest = subprocess.run(["openssl", "dgst", "-sha256", "-binary"], input=der, check=True,
                            capture_output=True).stdout
    return subprocess.run(["openssl", "base64"], input=digest, check=True, capture_output=True).stdout.decode().strip()


def substitute(text, old, new, count, example=EXAMPLE):
    """Replaces `old`, which must occur exactly `count` times: the example changes, the test notices."""
    found = text.count(old)
    if found != count:
        raise AssertionError(f"{example.name}: expected {count} x {old!r}, found {found}; update tests/proxy")
    return text.replace(old, new)


def render_site(upstream, https_port, http_port, cert, key, host_header="$host", example=EXAMPLE, upstream_count=1):
    """`upstream`: the port for the example's 127.0.0.1:8080, or {example's port: port}; each
    example port occurs `upstream_count` times (a server line may be in more than one upstream)."""
    site = example.read_text()
    sub = lambda text, old, new, count: substitute(text, old, new, count, example)
    site = sub(site, "listen 80;", f"listen 127.0.0.1:{http_port};", 1)
    site = sub(site, "listen 443 ssl http2;", f"listen 127.0.0.1:{https_port} ssl http2;", 1)
    ports = upstream if isinstance(upstream, dict) else {8080: upstream}
    # Each port where a server line names it (followed by ';' or its parameters), in one pass so
    # that a new port equal to another example port is not replaced again.
    for old in ports:
        found = len(re.findall(rf"server 127\.0\.0\.1:{old}[; ]", site))
        if found != upstream_count:
            raise AssertionError(f"{example.name}: expected {upstream_count} server lines for port {old}, "
                                 f"found {found}; update tests/proxy")
    named = {int(p) for p in re.findall(r"server 127\.0\.0\.1:(\d+)(?=[; ])", site)}
    if named != set(ports):
        raise AssertionError(f"{example.name}: its server lines name ports {sorted(named)}, the test "
                             f"gives {sorted(ports)}; update tests/proxy")
    site = re.sub(r"server 127\.0\.0\.1:(\d+)(?=[; ])", lambda m: f"server 127.0.0.1:{ports[int(m.group(1))]}", site)
    site = sub(site, f"/etc/ssl/certs/{NAME}.pem", str(cert), 1)
    site = sub(site, f"/etc/ssl/private/{NAME}.key", str(key), 1)
    if host_header != "$host":
        site = sub(site, "proxy_set_header Host $host;", f"proxy_set_header Host {host_header};", 2)
    return site


class NginxProxy:
    """nginx with the example config in front of 127.0.0.1:`upstream` (or of several upstreams,
    see render_site)."""

    def __init__(self, upstream, host_header="$host", example=EXAMPLE, upstream_count=1):
        self.upstream = upstream
        self.host_header = host_header
        self.example = example
        self.upstream_count = upstream_count
        self.dir = None
        self.proc = None
        self.https_port = self.http_port = 0

    def __enter__(self):
        self.start()
        return self

    def __exit__(self, *exc):
        self.stop()

    def start(self):
        nginx = shutil.which("nginx") or "/usr/sbin/nginx"
        if not os.path.exists(nginx):
            raise SystemExit("no nginx: apt-get install nginx (.ci/apt-packages, group test)")
        self.dir = pathlib.Path(tempfile.mkdtemp(prefix="hstsim-nginx-"))
        self.spki = make_certificates(self.dir)
        self.ca_file = self.dir / "ca.pem"
        for sub in ("client", "proxy", "fastcgi", "uwsgi", "scgi"):
            (self.dir / "tmp" / sub).mkdir(parents=True)
        # Ports are probed free, then taken by nginx: another process may win the race, so retry.
        for attempt in range(5):
            self.https_port, self.http_port = free_port(), free_port()
            site = render_site(self.upstream, self.https_port, self.http_port, self.dir / "server.pem",
                               self.dir / "server.key", self.host_header, self.example, self.upstream_count)
            (self.dir / "hstsim.conf").write_text(site)
            d = self.dir
            (d / "nginx.conf").write_text(
                # As root, nginx's workers would switch to an unprivileged user that cannot read
                # this private folder; they stay root (this is a test on loopback only).
                ("user root;\n" if os.geteuid() == 0 else "")
                + f"worker_processes 1;\npid {d}/nginx.pid;\nerror_log {d}/error.log info;\n"
                "events { worker_connections 512; }\n"
                "http {\n"
                f"  access_log {d}/access.log;\n"
                + "".join(f"  {m}_temp_path {d}/tmp/{m.split('_')[0]};\n"
                          for m in ("client_body", "proxy", "fastcgi", "uwsgi", "scgi"))
                + f"  include {d}/hstsim.conf;\n}}\n")
            self.proc = subprocess.Popen(
                ["nginx", "-p", str(d), "-c", str(d / "nginx.conf"), "-e", str(d / "error.log"), "-g", "daemon off;"],
                executable=nginx, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
            if self._wait_ready():
                return self
            err = self.proc.stderr.read() if self.proc.poll() is not None else ""
            self._kill()
            log = (d / "error.log").read_text() if (d / "error.log").exists() else ""
            if "Address already in use" not in err + log or attempt == 4:
                raise RuntimeError(f"nginx did not start: {err}\n{log[-2000:]}")
        return self

    def _wait_ready(self):
        deadline = time.time() + 10
        while time.time() < deadline:
            if self.proc.poll() is not None:
                return False
            try:
                for port in (self.https_port, self.http_port):
                    socket.create_connection(("127.0.0.1", port), timeout=1).close()
                return True
            except OSError:
                time.sleep(0.05)
        return False

    def _kill(self):
        if self.proc and self.proc.poll() is None:
            self.proc.terminate()  # nginx's fast shutdown; its workers go with the master
            try:
                self.proc.wait(10)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        self.proc = None

    def stop(self):
        self._kill()
        if self.dir:
            shutil.rmtree(self.dir, ignore_errors=True)
            self.dir = None

    def error_log(self):
        p = self.dir / "error.log"
        return p.read_text() if p.exists() else ""

    def context(self):
        """A client TLS context that trusts this run's CA only, and checks the name."""
        return ssl.create_default_context(cafile=str(self.ca_file))

    def origin(self):
        return f"https://{NAME}:{self.https_port}"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--upstream", type=int, required=True, help="the port hstsim serves on (127.0.0.1)")
    ap.add_argument("--host-header", default="$host", help="what nginx sends as Host ($host as shipped, or $http_host)")
    args = ap.parse_args()
    proxy = NginxProxy(args.upstream, args.host_header)
    signal.signal(signal.SIGTERM, lambda *_: (proxy.stop(), sys.exit(0)))
    proxy.start()
    try:
        print(json.dumps({"https_port": proxy.https_port, "http_port": proxy.http_port, "name": NAME,
                          "spki": proxy.spki, "ca_file": str(proxy.ca_file)}), flush=True)
        sys.stdin.read()  # until the parent closes it (or goes away)
    finally:
        proxy.stop()


if __name__ == "__main__":
    main()
