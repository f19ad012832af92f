# smd-server + Prometheus + a load job, on the host network (these machines run podman
# without bridge networking; see ../../docs/DEPLOY.md). Grafana: add compose.grafana.yaml.
#
#   scripts/container-image.sh smd:latest                 # the image (no registry needed)
#   podman-compose -f deploy/compose/compose.yaml up -d
#   podman-compose -f deploy/compose/compose.yaml -f deploy/compose/compose.grafana.yaml up -d
#
# Ports (override in the environment): gRPC ${SMD_GRPC_PORT:-50051}, metrics
# ${SMD_METRICS_PORT:-9464}, Prometheus ${SMD_PROMETHEUS_PORT:-9090}, Grafana 3000.
version: "3.8"
services:
  smd:
    image: ${SMD_IMAGE:-smd:latest}
    network_mode: host
    environment:
      SMD_ADDRESS: 127.0.0.1:${SMD_GRPC_PORT:-50051}
      SMD_METRICS_ADDRESS: 127.0.0.1:${SMD_METRICS_PORT:-9464}
      SMD_LOG_FORMAT: json
    restart: unless-stopped

  prometheus:
    build:
      context: prometheus
    image: smd-prometheus:latest
    network_mode: host
    command:
      - --web.listen-address=127.0.0.1:${SMD_PROMETHEUS_PORT:-9090}
      - --storage.tsdb.path=/prometheus
    environment:
      SMD_METRICS_PORT: ${SMD_METRICS_PORT:-9464}
    restart: unless-stopped

  # A load job: smd-client bench from the same image, a few calls a second for a minute.
  load:
    image: ${SMD_IMAGE:-smd:latest}
    network_mode: host
    entrypoint: smd-client
    command: ["bench", "--server", "127.0.0.1:${SMD_GRPC_PORT:-50051}", "--rate", "${SMD_LOAD_RATE:-1}",
              "--requests", "${SMD_LOAD_REQUESTS:-60}", "--frames", "40", "--steps", "10"]
    depends_on: [smd]
    restart: "no"
