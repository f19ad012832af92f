# smd-server's flags, as the SMD_* environment variables it reads (docs/SERVER.md).
apiVersion: v1
kind: ConfigMap
metadata:
  name: smd-server-config
data:
  SMD_MODEL: /opt/smd/models/smd-default.smdmodel
  SMD_ADDRESS: 0.0.0.0:50051
  SMD_METRICS_ADDRESS: 0.0.0.0:9464
  SMD_MAX_ROWS: "48"
  SMD_MAX_QUEUE: "64"
  SMD_GRACE_SECONDS: "30"
  SMD_LOG_FORMAT: json
  SMD_LOG_LEVEL: info
