# CPU nodes: the image as built by the Dockerfile's default target.
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
resources:
  - ../../base
images:
  - name: smd
    newName: registry.example.com/smd
    newTag: latest
