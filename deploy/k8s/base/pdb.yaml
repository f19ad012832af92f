apiVersion: policy/v1
kind: PodDisruptionBudget
metadata:
  name: smd-server
spec:
  minAvailable: 1
  selector:
    matchLabels:
      app.kubernetes.io/component: server
