# smd on Kubernetes: the common manifests. Render an overlay, not this directory:
#   kubectl kustomize deploy/k8s/overlays/cpu | kubectl apply -f -
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
commonLabels:
  app.kubernetes.io/name: smd
  app.kubernetes.io/part-of: smd
resources:
  - configmap.yaml
  - deployment.yaml
  - service.yaml
  - service-headless.yaml
  - hpa.yaml
  - pdb.yaml
  - servicemonitor.yaml
  - networkpolicy.yaml
  - prometheus-adapter-rules.yaml
