# GPU nodes: the CUDA image (docker build --build-arg TORCH=cuda), one GPU per pod, the
# model on cuda, more rows per step (a GPU forward costs about the same up to many rows).
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
resources:
  - ../../base
images:
  - name: smd
    newName: registry.example.com/smd
    newTag: latest-cuda
patchesStrategicMerge:
  - gpu-patch.yaml
