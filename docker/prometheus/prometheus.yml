# Prometheus scraping one `hstsim serve`. Check it with `promtool check config prometheus.yml`
# (tests/tools runs this file, with the port changed, against a real server).
#
# /metrics is a read: it stays open when the server runs with --token (only POST, DELETE and /ws
# need the token). The job still sends the token as a bearer credential, read from a file so that
# it stays out of this file: it keeps working unchanged behind a reverse proxy that checks the
# header. Without --token, delete the `authorization` block (or leave the file empty).
global:
  scrape_interval: 5s       # the simulation moves fast; the real-time factor is over the last second
  evaluation_interval: 15s

scrape_configs:
  - job_name: hstsim
    metrics_path: /metrics  # /hstsim/metrics under --base-path /hstsim/
    scheme: http
    authorization:
      type: Bearer
      credentials_file: hstsim.token   # relative to this file: the value of --token, alone
    static_configs:
      - targets: ["127.0.0.1:8080"]
        labels:
          instance_name: hstsim-local
