# For the Prometheus Operator: scrape every pod's /metrics through the regular Service.
apiVersion: monitoring.coreos.com/v1
kind: ServiceMonitor
metadata:
  name: smd-server
spec:
  selector:
    matchLabels:
      app.kubernetes.io/component: server
  endpoints:
    - port: metrics
      path: /metrics
      interval: 15s
