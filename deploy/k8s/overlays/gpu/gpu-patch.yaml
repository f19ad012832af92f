apiVersion: apps/v1
kind: Deployment
metadata:
  name: smd-server
spec:
  template:
    spec:
      nodeSelector:
        nvidia.com/gpu.present: "true"
      tolerations:
        - key: nvidia.com/gpu
          operator: Exists
          effect: NoSchedule
      containers:
        - name: smd-server
          env:
            - name: SMD_DEVICE
              value: cuda
            - name: SMD_MAX_ROWS
              value: "192"
          resources:
            requests:
              cpu: "4"
              memory: 8Gi
            limits:
              memory: 16Gi
              nvidia.com/gpu: 1
---
apiVersion: v1
kind: ConfigMap
metadata:
  name: smd-server-config
data:
  SMD_MAX_QUEUE: "256"
