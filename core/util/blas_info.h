// Which BLAS the process runs on, so the tools can say so at start-up.
//
// LibTorch and Eigen (EIGEN_USE_BLAS) call libblas.so.3, which Debian's alternatives
// system points at either OpenBLAS or the reference BLAS. The reference BLAS is ~35x
// slower for a 1024^3 sgemm on these machines, so the tools warn loudly when it is active.
//
//   LogBlasInfo();   // first thing in main()
#ifndef SMD_CORE_UTIL_BLAS_INFO_H_
#define SMD_CORE_UTIL_BLAS_INFO_H_

#include <string>

namespace smd {

struct BlasInfo {
  std::string library;   // resolved path of the loaded libblas, or "unknown"
  std::string vendor;    // "OpenBLAS", "reference" or "unknown"
  std::string config;    // OpenBLAS build configuration, if OpenBLAS
  int threads = 0;       // OpenBLAS thread count, if OpenBLAS
  bool is_reference() const { return vendor == "reference"; }
};

// Inspects the running process (loaded libraries and OpenBLAS symbols). Thread-safe.
BlasInfo DetectBlas();

// Logs DetectBlas() at info level; at warn level, with the fix, when it is the reference.
void LogBlasInfo();

}  // namespace smd

#endif  // SMD_CORE_UTIL_BLAS_INFO_H_
