#!/usr/bin/env bash
# Installs exactly the Debian 12 packages smd needs to build, test and run.
# Idempotent and non-interactive: a second run installs nothing new.
#
#   sudo scripts/install-deps.sh        (or as root)
#
# Why each group is here:
#   toolchain      - compiler, CMake >= 3.25, Ninja, ccache (rebuilds across build dirs)
#   libtorch-dev   - the model runtime (LibTorch 1.13, CPU build)
#   openblas       - libopenblas0-pthread replaces reference BLAS for LibTorch and Eigen;
#                    without it a 1024^3 sgemm runs ~35x slower (4.3 vs 160 GFLOP/s here)
#   eigen/spectra  - sparse Laplacian and its lowest eigenpairs; LAPACKE for the dense path
#   abseil/spdlog  - Status/StatusOr, flags, logging
#   gtest/benchmark- tests and benchmarks
#   cli11/json     - command-line parsing of the smd tool, JSON manifests
#   libzip         - the ZIP container of .npz files (SMPL models, AMASS, NPZ export)
#   tinygltf       - glTF 2.0 (.glb) motion export
#   grpc/protobuf  - smd-server and smd-client (gRPC 1.51, Protobuf 3.21, protoc plugin)
#   wordnet        - open-vocabulary prompts: unknown words map onto the model's vocabulary
#                    through synonyms, derived forms and hypernyms (libwordnet + its database)
#   prometheus-cpp - the server's metrics registry and /metrics endpoint (prometheus-cpp-dev;
#                    there is no libprometheus-cpp-dev)
#   cpp-httplib    - tests: the HTTP client that scrapes /metrics and queries Prometheus
#   openssl        - tests make throwaway TLS certificates
#   prometheus     - a real Prometheus scrapes smd-server in the integration tests
#   python3-grpcio - an independent gRPC client (Python stubs generated from the .proto)
#   chromium       - the viewer test drives a real headless browser (playwright-core)
#   clang          - libFuzzer, AddressSanitizer, UBSan for the fuzz targets (scripts/fuzz.sh)
#   podman ...     - the container test builds and runs the Dockerfile's image and the
#                    Compose stack (no Docker engine here; ../shared/docs/CONTAINERS.md)
#   node + npm     - web/: three.js for the viewer, the Khronos glTF validator, playwright-core,
#                    the Kubernetes schema validator
#   kubectl        - renders deploy/k8s overlays offline in the tests (Debian's, and any other)
#
# SMD_DEPS=build installs only what building the binaries needs (the container image's
# builder stage, Dockerfile): no test tools, browser or Node packages.
set -euo pipefail

build_packages=(
  build-essential cmake ninja-build pkg-config git ca-certificates ccache
  libtorch-dev
  libopenblas0-pthread libopenblas-dev
  libeigen3-dev libspectra-dev liblapacke-dev
  libabsl-dev libspdlog-dev libfmt-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libcli11-dev nlohmann-json3-dev zlib1g-dev libtinygltf-dev libzip-dev
  libgrpc++-dev libprotobuf-dev protobuf-compiler protobuf-compiler-grpc
  prometheus-cpp-dev
  wordnet-dev wordnet-base
)
test_packages=(
  openssl prometheus python3-grpcio python3-protobuf libcpp-httplib-dev
  clang libclang-rt-14-dev
  chromium
  podman runc debootstrap podman-compose
)
packages=("${build_packages[@]}")
if [ "${SMD_DEPS:-all}" != "build" ]; then packages+=("${test_packages[@]}"); fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages already installed"
else
  echo "install-deps: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# Make the pthread OpenBLAS the system BLAS/LAPACK (LibTorch links libblas.so.3 through
# the alternatives system; the reference BLAS would otherwise win if installed first).
arch_dir=/usr/lib/x86_64-linux-gnu
if [ -e "$arch_dir/openblas-pthread/libblas.so.3" ]; then
  $SUDO update-alternatives --set "libblas.so.3-x86_64-linux-gnu" \
    "$arch_dir/openblas-pthread/libblas.so.3" >/dev/null
  $SUDO update-alternatives --set "liblapack.so.3-x86_64-linux-gnu" \
    "$arch_dir/openblas-pthread/liblapack.so.3" >/dev/null
fi

if [ "${SMD_DEPS:-all}" = "build" ]; then exit 0; fi

# Node.js for web/ (any packaged Node >= 18; a nodesource build also brings npm), then the
# npm packages pinned by web/package-lock.json.
if ! command -v npm >/dev/null 2>&1; then
  echo "install-deps: installing nodejs npm"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get install -y -qq --no-install-recommends nodejs npm
fi
# kubectl renders the Kubernetes overlays offline (kubectl kustomize) in the tests. They
# render with Debian's kubectl (kubernetes-client 1.20, whose kustomize is v2, the oldest a
# user can have) and with any other kubectl on PATH. With no kubectl on PATH the package is
# installed; when another one owns /usr/bin/kubectl (a package of its own, e.g. Google
# Cloud's), Debian's is unpacked beside it into /opt/smd/kubernetes-client instead of
# replacing it (tests/deploy/manifests_test.cc looks in both places).
if ! command -v kubectl >/dev/null 2>&1; then
  echo "install-deps: installing kubernetes-client (kubectl)"
  $SUDO apt-get install -y -qq --no-install-recommends kubernetes-client
fi
debian_kubectl_dir=/opt/smd/kubernetes-client
if ! dpkg-query -W -f='${Status}' kubernetes-client 2>/dev/null | grep -q "install ok installed" && \
   [ ! -x "$debian_kubectl_dir/usr/bin/kubectl" ]; then
  echo "install-deps: unpacking Debian's kubernetes-client into $debian_kubectl_dir"
  kubectl_deb_dir="$(mktemp -d)"
  chmod 777 "$kubectl_deb_dir"  # apt-get download runs as _apt where it can
  (cd "$kubectl_deb_dir" && $SUDO apt-get download -qq kubernetes-client 2>/dev/null || \
     { $SUDO apt-get update -qq && $SUDO apt-get download -qq kubernetes-client; })
  $SUDO mkdir -p "$debian_kubectl_dir"
  $SUDO dpkg-deb -x "$kubectl_deb_dir"/kubernetes-client_*.deb "$debian_kubectl_dir"
  rm -rf "$kubectl_deb_dir"
fi
repo_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
if [ ! -d "$repo_root/web/node_modules" ] || \
   [ "$repo_root/web/package-lock.json" -nt "$repo_root/web/node_modules" ]; then
  echo "install-deps: npm ci in web/"
  (cd "$repo_root/web" && npm ci --no-audit --no-fund --loglevel=error)
  touch "$repo_root/web/node_modules"
fi
