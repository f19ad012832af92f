#!/usr/bin/env bash
# Builds the smd container image with podman on a machine without a Docker engine or a
# registry (../shared/docs/CONTAINERS.md): the Debian base image comes from debootstrap
# (cached as a tarball under ~/.cache/smd), and the host's ccache directory is mounted
# into the build so it reuses objects compiled on the host or by earlier image builds.
#
#   scripts/container-image.sh [TAG]        (default smd:latest; extra podman build
#                                            arguments in $SMD_PODMAN_BUILD_ARGS)
# Sets nothing up globally: podman runs with the flags this sandbox needs ($PODMAN below).
set -euo pipefail
cd "$(dirname "$0")/.."
tag="${1:-smd:latest}"
source scripts/podman-env.sh

cache="${XDG_CACHE_HOME:-$HOME/.cache}/smd"
# The host's ccache: scripts/build.sh keys it by paths relative to the checkout, as the
# image build does (CCACHE_BASEDIR=/src), so objects compiled on the host are reused.
ccache_dir="$(ccache --get-config cache_dir 2>/dev/null || echo "$cache/ccache")"
mkdir -p "$ccache_dir"
if ! $PODMAN image exists localhost/debian:bookworm; then
  base_tar="$cache/debian-bookworm-minbase.tar"
  if [ ! -s "$base_tar" ]; then
    echo "container-image: debootstrap bookworm (minbase; a few minutes, once)"
    rootfs="$(mktemp -d)/rootfs"
    $SUDO debootstrap --variant=minbase bookworm "$rootfs" >/dev/null
    $SUDO tar -C "$rootfs" -c . > "$base_tar.tmp" && mv "$base_tar.tmp" "$base_tar"
    $SUDO rm -rf "$(dirname "$rootfs")"
  fi
  $PODMAN import "$base_tar" localhost/debian:bookworm >/dev/null
fi
# --format docker keeps the HEALTHCHECK (OCI images have no such field).
# shellcheck disable=SC2086
$PODMAN build --pull=never --network=host --format docker \
  -v "$ccache_dir:/ccache" ${SMD_PODMAN_BUILD_ARGS:-} -t "$tag" .
echo "container-image: built $tag"
