#!/usr/bin/env bash
# The test command: installs dependencies, builds everything and runs every test.
# A run that collects no tests fails (--no-tests=error).
#
#   scripts/test.sh
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
cd "${SMD_BUILD_DIR:-build}"
ctest --output-on-failure --no-tests=error -j "${SMD_JOBS:-$(nproc)}" --timeout 900
