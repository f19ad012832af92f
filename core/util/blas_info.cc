#include "core/util/blas_info.h"

#include <dlfcn.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "spdlog/spdlog.h"

// Declared by every BLAS so the linker keeps libblas loaded even in programs (like smd's
// tests) that reach it only through LibTorch.
extern "C" float sdot_(const int* n, const float* x, const int* incx, const float* y,
                       const int* incy);

namespace smd {

BlasInfo DetectBlas() {
  BlasInfo info;
  info.library = "unknown";
  info.vendor = "unknown";
  {
    // Touch BLAS once so it is surely mapped before we read the process map.
    const int n = 1, inc = 1;
    const float x = 1.0f;
    (void)sdot_(&n, &x, &inc, &x, &inc);
  }
  std::ifstream maps("/proc/self/maps");
  std::string line;
  while (std::getline(maps, line)) {
    const size_t slash = line.find('/');
    if (slash == std::string::npos) continue;
    const std::string path = line.substr(slash);
    if (path.find("libblas.so") == std::string::npos) continue;
    std::error_code ec;
    const std::filesystem::path real = std::filesystem::canonical(path, ec);
    info.library = ec ? path : real.string();
    break;
  }
  using ConfigFn = char* (*)();
  using ThreadsFn = int (*)();
  auto config = reinterpret_cast<ConfigFn>(dlsym(RTLD_DEFAULT, "openblas_get_config"));
  auto threads = reinterpret_cast<ThreadsFn>(dlsym(RTLD_DEFAULT, "openblas_get_num_threads"));
  if (info.library.find("openblas") != std::string::npos || config != nullptr) {
    info.vendor = "OpenBLAS";
    if (config != nullptr) info.config = config();
    if (threads != nullptr) info.threads = threads();
  }
  // Debian's reference BLAS lives in .../blas/libblas.so.3 (package libblas3).
  if (info.library.find("/blas/libblas.so") != std::string::npos &&
      info.library.find("openblas") == std::string::npos) {
    info.vendor = "reference";
  }
  return info;
}

void LogBlasInfo() {
  const BlasInfo info = DetectBlas();
  if (info.is_reference()) {
    spdlog::warn(
        "BLAS: reference BLAS ({}) is active: matrix products run ~35x slower. "
        "Install libopenblas0-pthread (scripts/install-deps.sh does) and select it with "
        "update-alternatives --set libblas.so.3-x86_64-linux-gnu "
        "/usr/lib/x86_64-linux-gnu/openblas-pthread/libblas.so.3",
        info.library);
    return;
  }
  if (info.vendor == "OpenBLAS") {
    spdlog::info("BLAS: OpenBLAS, {} threads ({}) [{}]", info.threads, info.config,
                 info.library);
  } else {
    spdlog::warn("BLAS: could not identify the BLAS library ({})", info.library);
  }
}

}  // namespace smd
