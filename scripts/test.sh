#!/usr/bin/env bash
# The test command: installs dependencies, builds everything and runs every test.
# A run that collects no tests fails (--no-tests=error).
#
#   scripts/test.sh
#
# In CI (CI=true), or with SMD_CONTAINER_TESTS=1, the tests include the containers for
# real (scripts/container-test.sh). Their slowest part is downloading, for the image's base
# (debootstrap) and its packages, so that part (the Dockerfile's "deps" stage) starts
# here in the background while the host build compiles; the image build in the test then
# only compiles, from the host build's ccache.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
build_dir="${SMD_BUILD_DIR:-build}"
mkdir -p "$build_dir"
deps_pid=""
if [ "${CI:-}" = "true" ] || [ "${SMD_CONTAINER_TESTS:-0}" = "1" ]; then
  export SMD_CONTAINER_TESTS=1
  echo "test: building the container image's dependency stage in the background ($build_dir/container-deps.log)"
  SMD_PODMAN_BUILD_ARGS="--target deps" scripts/container-image.sh localhost/smd-deps:latest \
    > "$build_dir/container-deps.log" 2>&1 &
  deps_pid=$!
fi
scripts/build.sh
if [ -n "$deps_pid" ] && ! wait "$deps_pid"; then
  # The container test builds the stage again and fails with its own message if it must.
  echo "test: the image's dependency stage failed; its log:"
  tail -30 "$build_dir/container-deps.log"
fi
cd "$build_dir"
ctest --output-on-failure --no-tests=error -j "${SMD_JOBS:-$(nproc)}" --timeout 900
# In CI (or with SMD_FUZZ_TESTS=1), the fuzz targets after the tests: a clang build in
# build-fuzz and every target for 30 s (scripts/fuzz.sh); any finding fails the command.
if [ "${CI:-}" = "true" ] || [ "${SMD_FUZZ_TESTS:-0}" = "1" ]; then
  cd - >/dev/null
  scripts/fuzz.sh
fi
