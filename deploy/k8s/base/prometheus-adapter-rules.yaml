# prometheus-adapter's rule for the HPA's custom metric: smd_pending_denoise_steps of
# each pod, as the Pods metric of the same name. Mount this ConfigMap as the adapter's
# config (e.g. helm prometheus-community/prometheus-adapter with rules.existing).
apiVersion: v1
kind: ConfigMap
metadata:
  name: smd-prometheus-adapter-rules
data:
  config.yaml: |
    rules:
      - seriesQuery: 'smd_pending_denoise_steps{namespace!="",pod!=""}'
        resources:
          overrides:
            namespace: {resource: "namespace"}
            pod: {resource: "pod"}
        name:
          matches: "smd_pending_denoise_steps"
          as: "smd_pending_denoise_steps"
        metricsQuery: 'max by (<<.GroupBy>>) (<<.Series>>{<<.LabelMatchers>>})'
