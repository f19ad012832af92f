# Debian's Prometheus (no registry here: FROM resolves to the local debootstrap image).
FROM debian:bookworm
RUN apt-get update -qq && apt-get install -y -qq --no-install-recommends prometheus && \
    rm -rf /var/lib/apt/lists/* && mkdir -p /prometheus && chown prometheus /prometheus
COPY prometheus.yml /etc/prometheus/prometheus.yml.in
# The scrape target's port comes from the environment at start.
ENTRYPOINT ["/bin/sh", "-c", "sed \"s/SMD_METRICS_PORT/${SMD_METRICS_PORT:-9464}/\" /etc/prometheus/prometheus.yml.in > /tmp/prometheus.yml && exec /usr/bin/prometheus --config.file=/tmp/prometheus.yml \"$@\"", "--"]
USER prometheus
