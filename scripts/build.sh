#!/usr/bin/env bash
# Configures and builds smd into ./build (or $SMD_BUILD_DIR). Used by the README's two
# commands; safe to re-run (incremental).
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir="${SMD_BUILD_DIR:-build}"
# Paths relative to the checkout in ccache's keys, so the container image build (sources
# at /src, scripts/container-image.sh) reuses the objects compiled here.
# The compiler is identified by its content, not its mtime, which differs in the image.
# ccache also hashes the locale variables (they change the compiler's messages): one
# fixed locale here and in the image, or no object compiled here is reused there.
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$PWD}" CCACHE_NOHASHDIR="${CCACHE_NOHASHDIR:-1}" \
  CCACHE_COMPILERCHECK="${CCACHE_COMPILERCHECK:-content}" LANG=C.UTF-8
unset LC_ALL LC_CTYPE LC_MESSAGES
jobs="${SMD_JOBS:-$(nproc)}"
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo "$@"
cmake --build "$build_dir" -j "$jobs"
