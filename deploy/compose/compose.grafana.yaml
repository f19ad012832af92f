# Grafana with the smd dashboard provisioned (datasource: the stack's Prometheus).
# Grafana is not packaged in Debian; this pulls grafana/grafana from Docker Hub.
version: "3.8"
services:
  grafana:
    image: docker.io/grafana/grafana:11.3.0
    network_mode: host
    environment:
      GF_AUTH_ANONYMOUS_ENABLED: "true"
      GF_AUTH_ANONYMOUS_ORG_ROLE: Viewer
      SMD_PROMETHEUS_PORT: ${SMD_PROMETHEUS_PORT:-9090}
    volumes:
      - ./grafana/provisioning:/etc/grafana/provisioning:ro
      - ./grafana/dashboards:/var/lib/grafana/dashboards:ro
    depends_on: [prometheus]
