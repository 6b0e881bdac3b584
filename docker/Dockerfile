# hstsim on Debian bookworm: the same dependency script as CI (.ci/deps, .ci/apt-packages).
#   docker build -f docker/Dockerfile -t hstsim .
#   docker run --rm -p 127.0.0.1:8080:8080 hstsim            # the dashboard on the default scenario
#   docker run --rm -v "$PWD/out:/out" hstsim run --scenario paper-case2 --out /out
FROM debian:bookworm
WORKDIR /src
COPY .ci/deps .ci/apt-packages .ci/
RUN .ci/deps && rm -rf /var/lib/apt/lists/*
COPY . .
RUN ./dev.sh build release \
 && install -m 755 build/release/server/hstsim /usr/local/bin/hstsim \
 && mkdir -p /usr/local/share/hstsim && cp -r build/release/web /usr/local/share/hstsim/web
EXPOSE 8080
# Inside a container the server must listen on all of the container's interfaces; publish the
# port on the host's loopback only (-p 127.0.0.1:8080:8080), or set --token.
ENTRYPOINT ["hstsim"]
CMD ["serve", "--bind", "0.0.0.0", "--port", "8080", "--web-root", "/usr/local/share/hstsim/web"]
