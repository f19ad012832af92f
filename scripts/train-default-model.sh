#!/usr/bin/env bash
# Reproduces the bundled default model, models/smd-default.smdmodel, from nothing but this
# repository: smd's procedural bodies and motions (no downloads), the `cpu` presets, fixed
# seeds. About 12 min for the dataset, 11 for the shape encoder and 55 of training on 2 CPU
# cores (15 Dec 2026); every stage shows progress, and the training stage resumes from its
# checkpoint if interrupted.
#
#   scripts/train-default-model.sh            (work in out/default-model)
set -euo pipefail
cd "$(dirname "$0")/.."
smd="${SMD_BUILD_DIR:-build}/tools/smd"
work="${SMD_WORK_DIR:-out/default-model}"
mkdir -p "$work"

if [[ ! -f "$work/data/manifest.json" ]]; then
  "$smd" data build --source procedural --subjects 500 --clips 5000 --seed 1 --mirror --k 256 \
    --threads 2 --out "$work/data"
fi
if [[ ! -f "$work/shape/shape.smdshape" ]]; then
  "$smd" train-shape --config models/smd-default.shape.json --dataset "$work/data" \
    --out "$work/shape"
fi
"$smd" train --config models/smd-default.train.json --dataset "$work/data" \
  --shape-model "$work/shape/shape.smdshape" --out "$work/train"
cp "$work/train/model.smdmodel" models/smd-default.smdmodel
echo "wrote models/smd-default.smdmodel"
