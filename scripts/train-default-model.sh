#!/usr/bin/env bash
# Reproduces the default model, models/smd-default.smdmodel, from this repository and the
# open data beside it: smd's procedural bodies and motions with the CMU motion capture of
# ../shared/data/cmu-mocap mixed in (a quarter of the training samples; docs/MODEL.md "Real
# capture in the training data"), the `cpu` presets, fixed seeds. About 15 min for the
# dataset, 8 for the shape encoder and 50-65 of training on 2 CPU cores (22 Dec 2026);
# every stage shows progress, and the training stage resumes from its checkpoint if
# interrupted. One LibTorch thread unless OMP_NUM_THREADS says otherwise: on 2 cores it
# trains 2-3.5x faster than two (docs/PERFORMANCE.md, "Training threads").
#
#   scripts/train-default-model.sh            (work in out/default-model)
#   SMD_SHARED_DATA=/data scripts/train-default-model.sh   (the open data elsewhere)
set -euo pipefail
cd "$(dirname "$0")/.."
export OMP_NUM_THREADS="${OMP_NUM_THREADS:-1}"
smd="${SMD_BUILD_DIR:-build}/tools/smd"
work="${SMD_WORK_DIR:-out/default-model}"
cmu="${SMD_SHARED_DATA:-../shared/data}/cmu-mocap"
mkdir -p "$work"

if [[ ! -f "$work/data/manifest.json" ]]; then
  "$smd" data build --source procedural --subjects 500 --clips 5000 --seed 1 --mirror --k 256 \
    --bvh-dir "$cmu/bvh" --bvh-dir "$cmu/bvh-mb" --descriptions "$cmu/descriptions.tsv" \
    --captions "$cmu/captions.tsv" --mapping models/retarget/cmu_daz_to_smpl.json \
    --mapping models/retarget/cmu_asf_to_smpl.json --mapping models/retarget/cmu_mb_to_smpl.json \
    --capture-weight 0.25 --threads 2 --out "$work/data"
fi
if [[ ! -f "$work/shape/shape.smdshape" ]]; then
  "$smd" train-shape --config models/smd-default.shape.json --dataset "$work/data" \
    --out "$work/shape"
fi
"$smd" train --config models/smd-default.train.json --dataset "$work/data" \
  --shape-model "$work/shape/shape.smdshape" --out "$work/train"
cp "$work/train/model.smdmodel" models/smd-default.smdmodel
# The sampling defaults chosen from smd eval motion's guidance grid (docs/EVAL.md).
"$smd" model defaults --model models/smd-default.smdmodel --sampler ddim --steps 50 \
  --guidance-dynamic 1.5 --guidance-shape 0.7
echo "wrote models/smd-default.smdmodel"
