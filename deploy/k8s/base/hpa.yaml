# Scale on queued work: smd_pending_denoise_steps per pod (denoising steps of accepted
# requests not yet run), served to the HPA by prometheus-adapter
# (prometheus-adapter-rules.yaml). 2000 pending steps is ~40 DDIM-50 requests waiting.
apiVersion: autoscaling/v2
kind: HorizontalPodAutoscaler
metadata:
  name: smd-server
spec:
  scaleTargetRef:
    apiVersion: apps/v1
    kind: Deployment
    name: smd-server
  minReplicas: 2
  maxReplicas: 10
  metrics:
    - type: Pods
      pods:
        metric:
          name: smd_pending_denoise_steps
        target:
          type: AverageValue
          averageValue: "2000"
  behavior:
    scaleUp:
      stabilizationWindowSeconds: 30
      policies:
        - type: Pods
          value: 2
          periodSeconds: 60
    scaleDown:
      stabilizationWindowSeconds: 300
      policies:
        - type: Pods
          value: 1
          periodSeconds: 120
