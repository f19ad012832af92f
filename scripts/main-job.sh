#!/usr/bin/env bash
# The main job: set up, build, then walk the most complete user path that exists so far,
# on smd's own procedural body (no downloads needed):
#   1. build the procedural body and describe its shape space;
#   2. sample a random body in a random pose (OBJ, opens in any mesh viewer);
#   3. compute the body's spectral basis and print its reconstruction-error table;
#   4. build a small procedural motion dataset (spectral coefficients, captions, splits);
#   5. export one of its motions as an OBJ sequence;
#   6. with the bundled default model (models/smd-default.smdmodel), generate "a person
#      walks forward" for the random body of step 2, as an OBJ sequence and an .npz.
#
#   scripts/main-job.sh            (outputs land in ./out)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
smd="${SMD_BUILD_DIR:-build}/tools/smd"
mkdir -p out

"$smd" body build
"$smd" body info
"$smd" body sample --random --seed 7 --pose random --out out/body-random.obj
"$smd" body sample --pose tpose --out out/body-tpose.obj
"$smd" basis out/body-tpose.obj --k 1024 --error-ply out/body-basis-error.ply
"$smd" data build --source procedural --subjects 10 --clips 40 --seed 1 --mirror \
  --out out/data-demo
"$smd" data info out/data-demo
"$smd" data export-clip out/data-demo --index 0 --out out/clip-demo
"$smd" body sample --random --seed 7 --pose tpose --out out/body-random-tpose.obj
"$smd" generate --model models/smd-default.smdmodel --mesh out/body-random.obj \
  --text "a person walks forward" --frames 80 --seed 1 --out out/walk/
"$smd" generate --model models/smd-default.smdmodel --mesh out/body-random-tpose.obj \
  --action jumping_jacks --frames 80 --seed 2 --out out/jumping-jacks.npz

cat <<'DONE'

main job done. Outputs in out/:
  body-random.obj          a random body in a random pose
  body-basis-error.ply     per-vertex spectral reconstruction error at k = 1024 (colours)
  data-demo/               a small procedural motion dataset (smd data info out/data-demo)
  clip-demo/frame_*.obj    one motion of that dataset as an OBJ sequence
  walk/frame_*.obj         the bundled model's "a person walks forward" on the random body
  jumping-jacks.npz        jumping jacks on the same body (vertices, joints, root, faces)
DONE
