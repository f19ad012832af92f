apiVersion: 1
datasources:
  - name: Prometheus
    uid: smd-prometheus
    type: prometheus
    access: proxy
    url: http://127.0.0.1:${SMD_PROMETHEUS_PORT}
    isDefault: true
