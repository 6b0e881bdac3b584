# hstsim as a container image, in two stages: a builder with the compilers, and a runtime stage
# with the binary, the dashboard's files and the preset scenarios only: no compiler, a non-root
# user, a health check on /api/health. Both stages install their packages with .ci/deps from
# .ci/apt-packages, the list CI uses ([runtime] alone in the runtime stage).
#
#   docker build -f docker/Dockerfile -t hstsim .        (podman build --format docker ... the same)
#   docker run --rm -p 127.0.0.1:8080:8080 hstsim        the dashboard on http://127.0.0.1:8080/
#   docker run --rm --user "$(id -u):$(id -g)" -v "$PWD/out:/out" hstsim run --scenario paper-case2
#
# docker/build_and_check.sh builds it with podman from a debootstrap base and checks all of this.

# The base of both stages; docker/build_and_check.sh passes an image it made with debootstrap
# (the same content as the official slim image).
ARG BASE_IMAGE=debian:bookworm-slim

FROM ${BASE_IMAGE} AS builder
# So that docker/build_and_check.sh can tell its superseded builder images from anyone else's.
LABEL hstsim.stage=builder
WORKDIR /src
COPY .ci/deps .ci/apt-packages .ci/
RUN .ci/deps && rm -rf /var/lib/apt/lists/*
# The dashboard's npm packages first (uPlot; the browser test's driver is not needed), so that a
# source change does not fetch them again. A build behind a TLS-intercepting proxy can hand its CA
# as the secret npm_ca (docker/build_and_check.sh passes $NODE_EXTRA_CA_CERTS); without it the
# system's CAs are used.
COPY web/package.json web/package-lock.json web/
RUN --mount=type=secret,id=npm_ca \
    cd web && NODE_EXTRA_CA_CERTS=/run/secrets/npm_ca npm ci --omit=dev --no-audit --no-fund --loglevel=error
COPY . .
# Only the binary and the dashboard's files: no tests, no benchmarks. ccache's folder is a build
# cache, so that rebuilding after a source change compiles only what changed
# (--build-arg HSTSIM_CCACHE=off compiles everything, to measure it).
ARG HSTSIM_CCACHE=on
RUN --mount=type=cache,target=/root/.cache/ccache \
    export CCACHE_DIR=/root/.cache/ccache && if [ "$HSTSIM_CCACHE" = off ]; then export CCACHE_DISABLE=1; fi \
 && cmake --preset release -DHSTSIM_BUILD_TESTS=OFF -DHSTSIM_BUILD_BENCHMARKS=OFF >/dev/null \
 && cmake --build --preset release --target hstsim hstsim_web \
 && strip build/release/server/hstsim build/release/server/libhstsim_render.so build/release/server/libhstsim_mat.so

FROM ${BASE_IMAGE} AS runtime
COPY .ci/deps .ci/apt-packages /tmp/ci/
RUN /tmp/ci/deps --only runtime && rm -rf /var/lib/apt/lists/* /var/cache/apt/*.bin /tmp/ci
# A fixed uid, so that a mounted folder can be given to it (chown 10001); or run with
# --user "$(id -u):$(id -g)" and the files are yours.
RUN groupadd --system --gid 10001 hstsim \
 && useradd --system --uid 10001 --gid hstsim --no-create-home --home-dir /nonexistent --shell /usr/sbin/nologin hstsim \
 && install -d -o hstsim -g hstsim /out
COPY --from=builder /src/build/release/server/hstsim /usr/local/bin/hstsim
# The renderer and matio, opened on first use from ../lib/hstsim beside the binary.
COPY --from=builder /src/build/release/server/libhstsim_render.so /src/build/release/server/libhstsim_mat.so /usr/local/lib/hstsim/
COPY --from=builder /src/build/release/web /usr/local/share/hstsim/web
COPY assets/scenarios /usr/local/share/hstsim/scenarios
COPY assets/lines /usr/local/share/hstsim/lines
# serve's options by environment, so that `docker run ... hstsim serve --token T` keeps them and the
# health check below finds the server (set HSTSIM_PORT and HSTSIM_BASE_PATH here, not as flags).
# Inside a container the server listens on all of the container's interfaces: publish the port on
# the host's loopback only (-p 127.0.0.1:8080:8080), or put a proxy with TLS and a token in front.
ENV HSTSIM_BIND=0.0.0.0 \
    HSTSIM_PORT=8080 \
    HSTSIM_WEB_ROOT=/usr/local/share/hstsim/web \
    HSTSIM_LINES_DIR=/usr/local/share/hstsim/lines
USER hstsim
WORKDIR /out
EXPOSE 8080
HEALTHCHECK --interval=30s --timeout=5s --start-period=10s --retries=3 \
  CMD curl -fsS -o /dev/null "http://127.0.0.1:${HSTSIM_PORT}${HSTSIM_BASE_PATH%/}/api/health" || exit 1
ENTRYPOINT ["hstsim"]
CMD ["serve"]
