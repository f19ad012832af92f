#!/usr/bin/env bash
# The main job: set up, build, then walk the most complete user path that exists so far,
# on smd's own procedural body (no downloads needed):
#   1. build the procedural body and describe its shape space;
#   2. sample a random body in a random pose (OBJ, opens in any mesh viewer);
#   3. compute the body's spectral basis and print its reconstruction-error table;
#   4. build a small procedural motion dataset (spectral coefficients, captions, splits);
#   5. export one of its motions as an OBJ sequence;
#   6. with the bundled default model (models/smd-default.smdmodel), generate "a person
#      walks forward" for the random body of step 2, as an OBJ sequence and an .npz;
#   6b. score the bundled model with the bundled evaluator (smd eval motion: FID,
#      R-precision, diversity, action accuracy, physical metrics and smoothness, beside a
#      Real row), as a table and an HTML report;
#   7. serve that model with smd-server, call it from an independent gRPC client (Python
#      stubs generated from proto/: health, reflection, 4 concurrent generations);
#   8. with smd-client: check health, generate "a person walks forward" for the random
#      body into out/walk.glb (checked by the Khronos glTF validator) and load the server
#      with a short bench; read its Prometheus metrics, stop it with SIGTERM (graceful
#      drain, exit 0) and print how to watch walk.glb in the web viewer.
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
# 6b. How good the bundled model is, against real motion (docs/EVAL.md); DDIM-20 and two
# draws keep this step to a few minutes on 2 cores.
"$smd" eval motion --model models/smd-default.smdmodel --sampler ddim-20 --motions 64 --repeats 2 \
  --no-progress --json out/eval-motion.json --html out/eval-motion.html

# 7. The service. Ports 0: the server picks free ones and prints them on stdout.
coproc SERVER { exec build/server/smd-server --model models/smd-default.smdmodel \
  --address 127.0.0.1:0 --metrics_address 127.0.0.1:0 2>out/smd-server.log; }
read -r metrics_line <&"${SERVER[0]}"
read -r listening_line <&"${SERVER[0]}"
echo "$metrics_line"
echo "$listening_line"
/usr/bin/python3 tests/server/python/independent_client.py --address "127.0.0.1:${listening_line##* }" \
  --proto-dir proto --work-dir out/python-client --concurrency 4

# 8. smd-client: health, a motion as glTF for the random body, a short load test.
client="${SMD_BUILD_DIR:-build}/client/smd-client"
server_address="127.0.0.1:${listening_line##* }"
"$client" health --server "$server_address"
"$client" generate --server "$server_address" --mesh out/body-random.obj \
  --text "a person walks forward" --seconds 4 --seed 1 --out out/walk.glb
node web/validate-gltf.mjs out/walk.glb
"$client" bench --server "$server_address" --concurrency 4 --requests 8 --frames 40 --steps 20
/usr/bin/python3 - "${metrics_line##* }" <<'PY'
import sys, urllib.request
text = urllib.request.urlopen("http://127.0.0.1:%s/metrics" % sys.argv[1]).read().decode()
for line in text.splitlines():
    if line.startswith(("smd_requests_total", "smd_generated_frames_total", "smd_denoise_steps_total")):
        print("metrics:", line)
PY
kill -TERM "$SERVER_PID"
wait "$SERVER_PID"
echo "smd-server drained and exited 0 (log: out/smd-server.log)"

cat <<'DONE'

main job done. Outputs in out/:
  body-random.obj          a random body in a random pose
  body-basis-error.ply     per-vertex spectral reconstruction error at k = 1024 (colours)
  data-demo/               a small procedural motion dataset (smd data info out/data-demo)
  clip-demo/frame_*.obj    one motion of that dataset as an OBJ sequence
  walk/frame_*.obj         the bundled model's "a person walks forward" on the random body
  jumping-jacks.npz        jumping jacks on the same body (vertices, joints, root, faces)
  eval-motion.html         smd eval motion's report on the bundled model (also .json)
  smd-server.log           the server's log of what it served
  walk.glb                 smd-client's "a person walks forward" on the random body (glTF)

Watch walk.glb in the viewer (three.js; ES modules need HTTP, not file://):
  python3 -m http.server 8000      # in the repository root
  open http://localhost:8000/web/?url=/out/walk.glb
or drop the file on https://gltf-viewer.donmccurdy.com/ or into Blender (File > Import > glTF).
DONE
