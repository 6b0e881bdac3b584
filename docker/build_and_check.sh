#!/usr/bin/env bash
# Builds docker/Dockerfile with Debian's podman, without a registry, and checks the image for real:
# the base image is a debootstrap bookworm root file system imported once and cached; then the
# build (timed), the image (no compiler, a non-root user, a health check, its size), `serve`
# (/api/health, the dashboard's files, a Host without port, the health check, a live snapshot
# equal by pixel to the same snapshot from the host's binary, a clean SIGTERM), `run` into a
# mounted folder (refused clearly when the folder is not writable; the files, their owner, and
# the trace equal to the host's byte for byte) and `snapshot` (decoded, equal to the host's).
# Every container it starts is removed at the end; the image stays (the next build reuses its layers).
#
#   docker/build_and_check.sh [--hstsim BIN] [--cold] [--refresh-base] [--if-enabled]
#
#   --hstsim BIN     the host's hstsim to compare with (default build/release/server/hstsim)
#   --cold           build every layer again, without ccache (to measure a build from nothing)
#   --refresh-base   debootstrap the base image again
#   --if-enabled     exit 77 (skipped) unless HSTSIM_CONTAINER_TEST=1: how ctest runs it
#
# Needs root or rootful podman: .ci/deps container (podman, runc, debootstrap, python3-pil).
# Environment: HSTSIM_IMAGE (default localhost/hstsim:check), HSTSIM_BASE_IMAGE (default
# localhost/hstsim-base:bookworm), HSTSIM_CACHE (where the base's tarball is kept, default
# ~/.cache/hstsim), NODE_EXTRA_CA_CERTS (handed to the build's npm as the secret npm_ca).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)

hstsim_bin=$root/build/release/server/hstsim
no_cache=()
refresh_base=false
while [ $# -gt 0 ]; do
  case "$1" in
    --hstsim) hstsim_bin=$2; shift ;;
    --cold) no_cache=(--no-cache --build-arg HSTSIM_CCACHE=off) ;;
    --refresh-base) refresh_base=true ;;
    --if-enabled)
      if [ "${HSTSIM_CONTAINER_TEST:-}" != 1 ]; then
        echo "container image check skipped: it builds the whole image (minutes on 2 cores); run it with HSTSIM_CONTAINER_TEST=1"
        exit 77
      fi ;;
    *) echo "build_and_check: unknown argument $1" >&2; exit 2 ;;
  esac
  shift
done

image=${HSTSIM_IMAGE:-localhost/hstsim:check}
base_image=${HSTSIM_BASE_IMAGE:-localhost/hstsim-base:bookworm}
cache=${HSTSIM_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/hstsim}
py=/usr/bin/python3  # Debian's, which sees python3-pil

for tool in podman runc debootstrap curl; do
  command -v "$tool" >/dev/null || { echo "build_and_check: $tool is missing: .ci/deps container" >&2; exit 1; }
done
$py -c 'import PIL' 2>/dev/null || { echo "build_and_check: python3-pil is missing: .ci/deps container" >&2; exit 1; }
[ -x "$hstsim_bin" ] || { echo "build_and_check: no hstsim at $hstsim_bin to compare with (./dev.sh build, or --hstsim BIN)" >&2; exit 1; }

# crun cannot run on this kind of host (cgroups v1 hybrid): runc. The limits must not exceed the
# calling shell's hard limits (a sandbox without CAP_SYS_RESOURCE cannot raise them).
cap() { local h; h=$(ulimit -H "$1"); if [ "$h" = unlimited ] || [ "$h" -gt "$2" ]; then echo "$2"; else echo "$h"; fi; }
nofile=$(cap -n 65536)
nproc=$(cap -u 4096)
podman=(podman --runtime runc)
limits=(--ulimit "nofile=$nofile:$nofile" --ulimit "nproc=$nproc:$nproc")
# A one-off container: without the image's health check, whose timer needs systemd (podman still
# logs that it has none: errors that change nothing, kept out of the container's own stderr).
once() { "${podman[@]}" --log-level fatal run --rm "${limits[@]}" --health-cmd none "$@"; }

work=$(mktemp -d /tmp/hstsim-container-check.XXXXXX)
containers=()
host_pid=""
cleanup() {
  local c
  for c in "${containers[@]}"; do "${podman[@]}" rm -f -t 5 "$c" >/dev/null 2>&1 || true; done
  if [ -n "$host_pid" ]; then kill "$host_pid" 2>/dev/null || true; wait "$host_pid" 2>/dev/null || true; fi
  rm -rf "$work"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

failures=0
ok() { echo "  ok: $*"; }
fail() { echo "  FAIL: $*"; failures=$((failures + 1)); }
check() { local what=$1; shift; if "$@"; then ok "$what"; else fail "$what"; fi; }
free_port() { $py -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'; }
now() { date +%s.%N; }
since() { $py -c "import sys; print(f'{float(sys.argv[2]) - float(sys.argv[1]):.1f}')" "$1" "$(now)"; }
mb() { $py -c "import sys; print(f'{int(sys.argv[1]) / 1e6:.1f} MB')" "$1"; }

# ---------------------------------------------------------------------------------------------
echo "== base image $base_image"
if $refresh_base || ! "${podman[@]}" image exists "$base_image"; then
  tarball=$cache/bookworm-slim.tar
  if $refresh_base || [ ! -s "$tarball" ]; then
    # The mirror this machine's apt uses, so that the build's apt reaches the same one.
    mirror=$(awk '/^URIs:/ {print $2; exit}' /etc/apt/sources.list.d/debian.sources 2>/dev/null || true)
    [ -n "$mirror" ] || mirror=$(awk '/^deb / {print $2; exit}' /etc/apt/sources.list 2>/dev/null || true)
    [ -n "$mirror" ] || mirror=http://deb.debian.org/debian
    t0=$(now)
    rootfs=$work/rootfs
    debootstrap --variant=minbase bookworm "$rootfs" "$mirror" >"$work/debootstrap.log" 2>&1 ||
      { tail -20 "$work/debootstrap.log"; echo "build_and_check: debootstrap failed" >&2; exit 1; }
    # The suites the official image has (updates and security too), when this machine lists them.
    if [ -f /etc/apt/sources.list.d/debian.sources ]; then
      cp /etc/apt/sources.list.d/debian.sources "$rootfs/etc/apt/sources.list.d/debian.sources"
      rm -f "$rootfs/etc/apt/sources.list"
    fi
    # As the official debian:bookworm-slim: start no services, install no documentation, manual
    # pages or translations (the copyright files stay), keep no package lists or downloads.
    printf '#!/bin/sh\nexit 101\n' >"$rootfs/usr/sbin/policy-rc.d"
    chmod 755 "$rootfs/usr/sbin/policy-rc.d"
    printf '%s\n' 'path-exclude /usr/share/doc/*' 'path-include /usr/share/doc/*/copyright' \
      'path-exclude /usr/share/man/*' 'path-exclude /usr/share/groff/*' 'path-exclude /usr/share/info/*' \
      'path-exclude /usr/share/lintian/*' 'path-exclude /usr/share/locale/*' >"$rootfs/etc/dpkg/dpkg.cfg.d/slim"
    find "$rootfs/usr/share/doc" -mindepth 1 -not -name copyright -not -type d -delete
    find "$rootfs/usr/share/doc" -mindepth 1 -type d -empty -delete
    rm -rf "$rootfs"/usr/share/man/* "$rootfs"/usr/share/groff/* "$rootfs"/usr/share/info/* \
      "$rootfs"/usr/share/lintian/* "$rootfs"/usr/share/locale/*
    rm -rf "$rootfs"/var/lib/apt/lists/* "$rootfs"/var/cache/apt/archives/*.deb "$rootfs"/var/log/*.log
    mkdir -p "$cache"
    tar -C "$rootfs" --numeric-owner -cf "$tarball.part" .
    mv "$tarball.part" "$tarball"
    rm -rf "$rootfs"
    echo "  debootstrap --variant=minbase bookworm from $mirror: $(since "$t0") s, $(mb "$(stat -c %s "$tarball")") of tar, cached in $tarball"
  fi
  old=$("${podman[@]}" image inspect -f '{{.Id}}' "$base_image" 2>/dev/null || true)
  "${podman[@]}" import -q --change 'CMD ["/bin/bash"]' "$tarball" "$base_image" >/dev/null
  # The base this replaces, unless earlier builds still stand on it.
  [ -z "$old" ] || "${podman[@]}" rmi "$old" >/dev/null 2>&1 || true
  echo "  imported $tarball"
else
  echo "  cached (--refresh-base to make it again)"
fi

# ---------------------------------------------------------------------------------------------
echo "== build $image"
secret=()
if [ -n "${NODE_EXTRA_CA_CERTS:-}" ] && [ -f "$NODE_EXTRA_CA_CERTS" ]; then
  secret=(--secret "id=npm_ca,src=$NODE_EXTRA_CA_CERTS")
fi
old=$("${podman[@]}" image inspect -f '{{.Id}}' "$image" 2>/dev/null || true)
started=$(date +%s)
t0=$(now)
# --format docker: the OCI format has no HEALTHCHECK.
"${podman[@]}" build --format docker --pull=never "${limits[@]}" "${no_cache[@]}" "${secret[@]}" \
  --build-arg "BASE_IMAGE=$base_image" -f docker/Dockerfile -t "$image" . >"$work/build.log" 2>&1 ||
  { tail -40 "$work/build.log"; echo "build_and_check: the build failed" >&2; exit 1; }
build_s=$(since "$t0")
# The image this build replaced (its layers stay as long as they are the cache of this one).
new=$("${podman[@]}" image inspect -f '{{.Id}}' "$image")
[ -z "$old" ] || [ "$old" = "$new" ] || "${podman[@]}" rmi "$old" >/dev/null 2>&1 || true
# And the builder stages of earlier builds (untagged, labelled by the Dockerfile): this build's
# stays, as the next one's cache.
for id in $("${podman[@]}" images -q --filter dangling=true --filter label=hstsim.stage=builder); do
  created=$("${podman[@]}" image inspect -f '{{.Created.Unix}}' "$id" 2>/dev/null || echo "$started")
  [ "$created" -ge "$started" ] || "${podman[@]}" rmi "$id" >/dev/null 2>&1 || true
done
cached_steps=$(grep -c -- '--> Using cache' "$work/build.log" || true)
if [ ${#no_cache[@]} -gt 0 ]; then mode="cold: no layer cache, no ccache"; else mode="$cached_steps steps from the layer cache"; fi
echo "  built in $build_s s ($mode)"

# ---------------------------------------------------------------------------------------------
echo "== the image"
size=$("${podman[@]}" image inspect -f '{{.Size}}' "$image")
base_size=$("${podman[@]}" image inspect -f '{{.Size}}' "$base_image")
echo "  size $(mb "$size") (the debootstrap base: $(mb "$base_size"))"
found=$(once --entrypoint /bin/sh "$image" -c \
  'for c in cc c++ gcc g++ cpp clang clang++ ld as make cmake ninja node npm; do command -v "$c"; done; true')
check "no compiler or build tool in the runtime stage${found:+ (found: $found)}" test -z "$found"
dev_pkgs=$(once --entrypoint /bin/sh "$image" -c \
  "dpkg-query -W -f '\${Package}\n' | grep -E -- '-dev$|^(gcc|g\+\+|cpp|clang|binutils|cmake)(-[0-9.]+)?$' || true")
check "no -dev or compiler packages${dev_pkgs:+ (found: $dev_pkgs)}" test -z "$dev_pkgs"
user=$("${podman[@]}" image inspect -f '{{.Config.User}}' "$image")
uid=$(once --entrypoint id "$image" -u)
check "runs as the non-root user hstsim (image user '$user', uid $uid)" test "$user" = hstsim -a "$uid" != 0
health_cmd=$("${podman[@]}" image inspect -f '{{.Config.Healthcheck.Test}}' "$image" 2>/dev/null || true)
check "a HEALTHCHECK on /api/health ($health_cmd)" grep -q 'api/health' <<<"$health_cmd"
version=$(once "$image" --version)
check "hstsim starts: $version" grep -q hstsim <<<"$version"

# ---------------------------------------------------------------------------------------------
echo "== serve"
port=$(free_port)
# No systemd here to run the health check's timer: disable the timer, run the check by hand below.
serve_id=$("${podman[@]}" run -d "${limits[@]}" --health-interval disable -p "127.0.0.1:$port:8080" "$image" 2>"$work/run-d.log")
containers+=("$serve_id")
url=http://127.0.0.1:$port
up=false
# Up, and the render thread has made its GL context (the renderer is "starting" until then).
for _ in $(seq 1 100); do
  if curl -fsS -o "$work/health.json" "$url/api/health" 2>/dev/null && ! grep -q '"starting"' "$work/health.json"; then
    up=true
    break
  fi
  sleep 0.2
done
if ! $up; then
  "${podman[@]}" logs "$serve_id" | tail -20
  echo "build_and_check: the server in the container did not answer /api/health with its renderer in 20 s" >&2
  exit 1
fi
check "/api/health: $(cat "$work/health.json")" $py -c \
  'import json, sys; h = json.load(open(sys.argv[1])); sys.exit(not (h["status"] == "ok" and h["renderer"] == "osmesa"))' \
  "$work/health.json"
check "a Host without the port (docker run -p 80:8080) is answered" \
  test "$(curl -s -o /dev/null -w '%{http_code}' -H 'Host: localhost' "$url/api/health")" = 200
check "a foreign Host is refused (DNS rebinding)" \
  test "$(curl -s -o /dev/null -w '%{http_code}' -H 'Host: rebind.example' "$url/api/health")" = 403
curl -fsS -o "$work/index.html" "$url/"
check "the dashboard's page" grep -q '<title>hstsim dashboard</title>' "$work/index.html"
check "the dashboard's uPlot and modules" \
  test "$(curl -fsS "$url/vendor/uPlot.iife.min.js" | wc -c)" -gt 10000 -a "$(curl -fsS "$url/js/main.js" | wc -c)" -gt 1000
curl -fsS -o "$work/scenarios.json" "$url/api/scenarios"
check "the presets" grep -q '"paper-case5"' "$work/scenarios.json"
"${podman[@]}" healthcheck run "$serve_id" >"$work/hc.txt" 2>"$work/hc.err" && hc=0 || hc=$?
check "podman healthcheck run: exit $hc $(tr '\n' ' ' <"$work/hc.txt")" test "$hc" = 0

# The same live run on the host's binary: after the same steps, the same snapshot to the pixel.
host_port=$(free_port)
"$hstsim_bin" serve --port "$host_port" >"$work/host-serve.log" 2>&1 &
host_pid=$!
for _ in $(seq 1 50); do curl -fsS -o /dev/null "http://127.0.0.1:$host_port/api/health" 2>/dev/null && break; sleep 0.1; done
for u in "$url" "http://127.0.0.1:$host_port"; do
  curl -fsS -H 'Content-Type: application/json' -d '{"action":"step","steps":250000}' "$u/api/control" >/dev/null
done
t_in=$(curl -fsS "$url/api/state" | $py -c 'import json, sys; print(json.load(sys.stdin)["t"])')
check "250000 steps in the container: t = $t_in s" $py -c "import sys; sys.exit(abs(float(sys.argv[1]) - 250) > 1e-9)" "$t_in"
curl -fsS -o "$work/live-container.png" "$url/api/snapshot.png?width=960&height=540&panels=distance,error,healthy"
curl -fsS -o "$work/live-host.png" "http://127.0.0.1:$host_port/api/snapshot.png?width=960&height=540&panels=distance,error,healthy"
kill "$host_pid"
wait "$host_pid" || true
host_pid=""

# Decodes both PNGs; the container's must be a real plot (the size asked for, a white page with
# dark axes and colour curves, not one flat colour) and equal to the host's pixel for pixel.
compare_png() {
  $py - "$1" "$2" "$3" "$4" <<'EOF'
import sys
from PIL import Image, ImageChops
got_path, want_path, w, h = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4])
got = Image.open(got_path)
got.load()
want = Image.open(want_path).convert(got.mode)
problems = []
if got.size != (w, h):
    problems.append(f"size {got.size}, asked {w}x{h}")
rgb = got.convert("RGB")
colours = rgb.getcolors(maxcolors=1 << 20) or []
by_count = sorted(colours, reverse=True)
background = by_count[0][1] if by_count else None
if len(colours) < 16:
    problems.append(f"only {len(colours)} colours")
if background is None or min(background) < 240:
    problems.append(f"the most common colour is {background}, not a light page")
dark = sum(n for n, c in colours if max(c) < 80)
vivid = sum(n for n, c in colours if max(c) - min(c) > 100)
if dark < 500:
    problems.append(f"{dark} dark pixels: no axes or labels")
if vivid < 500:
    problems.append(f"{vivid} coloured pixels: no curves")
diff = ImageChops.difference(rgb, want.convert("RGB"))
differing = sum(1 for p in diff.getdata() if p != (0, 0, 0)) if got.size == want.size else -1
if differing != 0:
    problems.append(f"{differing} pixels differ from the host's render")
print(f"{got.size[0]}x{got.size[1]} {got.mode}, {len(colours)} colours, {dark} dark and {vivid} coloured pixels, "
      f"{differing} pixels differ from the host's")
for p in problems:
    print("PROBLEM:", p)
sys.exit(1 if problems else 0)
EOF
}
out=$(compare_png "$work/live-container.png" "$work/live-host.png" 960 540) && r=0 || r=$?
check "GET /api/snapshot.png: $out" test "$r" = 0

"${podman[@]}" stop -t 10 "$serve_id" >/dev/null
code=$("${podman[@]}" inspect -f '{{.State.ExitCode}}' "$serve_id")
check "podman stop (SIGTERM to hstsim as PID 1): exit status $code" test "$code" = 0

# ---------------------------------------------------------------------------------------------
echo "== run and snapshot into a mounted folder"
run_args=(run --scenario paper-case2 --duration 300 --quiet --out /out)
"$hstsim_bin" run --scenario paper-case2 --duration 300 --quiet --out "$work/host-run" >/dev/null
"$hstsim_bin" snapshot --scenario paper-case3 --width 800 --height 450 --out "$work/host-case3.png" >/dev/null

# A folder the image's user cannot write: a clear refusal, nothing written.
mkdir -m 755 "$work/root-owned"
msg=$(once -v "$work/root-owned:/out" "$image" "${run_args[@]}" 2>&1 >/dev/null) && r=0 || r=$?
check "an unwritable folder: exit $r, \"$msg\"" test "$r" = 2 -a -z "$(ls -A "$work/root-owned")"
grep -q 'cannot write /out/trace.csv' <<<"$msg" || fail "the refusal names the file: $msg"

# The image's own user (uid 10001) into a folder given to it.
mkdir -m 755 "$work/as-image-user"
chown 10001:10001 "$work/as-image-user"
once -v "$work/as-image-user:/out" "$image" "${run_args[@]}"
owners=$(stat -c '%n %u:%g %a' "$work/as-image-user"/* | sed "s|$work/||" | tr '\n' ' ')
check "run as the image's user: $owners" test "$(stat -c '%u:%g' "$work/as-image-user"/* | sort -u)" = "10001:10001"
check "its trace.csv equals the host's byte for byte" cmp -s "$work/as-image-user/trace.csv" "$work/host-run/trace.csv"
same_metrics() {
  $py - "$1" "$2" <<'EOF'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:])
# Everything but the wall-clock timings must agree.
strip = lambda d: {k: v for k, v in d.items() if k not in ("wall_s", "steps_per_second")}
sys.exit(0 if strip(a) == strip(b) else 1)
EOF
}
check "its metrics.json equals the host's (wall times aside)" same_metrics "$work/as-image-user/metrics.json" "$work/host-run/metrics.json"

# As the calling user (docker run --user "$(id -u):$(id -g)"): here uid 4242 stands for that user.
mkdir -m 755 "$work/as-caller"
chown 4242:4242 "$work/as-caller"
once --user 4242:4242 -v "$work/as-caller:/out" "$image" "${run_args[@]}"
once --user 4242:4242 -v "$work/as-caller:/out" "$image" \
  snapshot --scenario /usr/local/share/hstsim/scenarios/paper-case3.json --width 800 --height 450 --out /out/case3.png
owners=$(stat -c '%n %u:%g %a' "$work/as-caller"/* | sed "s|$work/||" | tr '\n' ' ')
check "run and snapshot with --user 4242:4242: $owners" test "$(stat -c '%u:%g' "$work/as-caller"/* | sort -u)" = "4242:4242"
check "its trace.csv equals the host's byte for byte" cmp -s "$work/as-caller/trace.csv" "$work/host-run/trace.csv"
out=$(compare_png "$work/as-caller/case3.png" "$work/host-case3.png" 800 450) && r=0 || r=$?
check "hstsim snapshot of the image's paper-case3.json: $out" test "$r" = 0

# ---------------------------------------------------------------------------------------------
echo "== summary: image $image $(mb "$size"), build $build_s s, $failures failure(s)"
[ "$failures" -eq 0 ]
