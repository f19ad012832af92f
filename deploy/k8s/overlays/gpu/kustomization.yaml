# GPU nodes: the CUDA image (docker build --build-arg TORCH=cuda), one GPU per pod, the
# model on cuda, more rows per step (a GPU forward costs about the same up to many rows).
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
# `bases:`, not `resources:`, for the directory: Debian's kubectl (1.20, kustomize v2)
# loads only files from `resources`; kustomize v5 still reads `bases` (with a deprecation
# warning). tests/deploy/manifests_test.cc renders with both.
bases:
  - ../../base
images:
  - name: smd
    newName: registry.example.com/smd
    newTag: latest-cuda
patchesStrategicMerge:
  - gpu-patch.yaml
