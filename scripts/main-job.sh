#!/usr/bin/env bash
# The main job, for now: set up, build, then compute the spectral basis of a real body
# mesh (the CC0 MakeHuman body) and print its reconstruction-error table (paper Fig. 3).
#
#   scripts/main-job.sh
#
# The MakeHuman assets are read from ../shared/data/makehuman beside the checkout, or
# from $SMD_MAKEHUMAN_DIR (a copy of the MPFB2/MakeHuman asset tree: 3dobjs/base.obj and
# mesh_metadata/basemesh_vertex_groups.json).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
assets="${SMD_MAKEHUMAN_DIR:-../shared/data/makehuman}"
if [ ! -f "$assets/3dobjs/base.obj" ]; then
  echo "main-job: MakeHuman assets not found in $assets (set SMD_MAKEHUMAN_DIR)" >&2
  exit 1
fi
mkdir -p out
build_dir="${SMD_BUILD_DIR:-build}"
"$build_dir/tools/smd" basis "$assets/3dobjs/base.obj" \
  --group body --groups "$assets/mesh_metadata/basemesh_vertex_groups.json" --units dm \
  --error-ply out/makehuman-basis-error.ply
