apiVersion: 1
providers:
  - name: smd
    folder: smd
    type: file
    options:
      path: /var/lib/grafana/dashboards
