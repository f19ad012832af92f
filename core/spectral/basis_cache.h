// An on-disk cache of spectral bases keyed by topology hash and k. Every body of one
// topology shares one basis, and a k = 1024 basis of a 13k-vertex mesh takes ~30 s, so
// it is computed once per machine.
//
//   BasisCache cache("/home/me/.cache/smd/basis");
//   SMD_ASSIGN_OR_RETURN(SpectralBasis basis, cache.GetOrCompute(mesh, {.k = 1024}));
//
// Files are `<topology hash, 16 hex digits>-k<k>.smdbasis`. A request for k is served by
// the smallest cached k' >= k (a prefix of a larger basis is the smaller basis).
// Thread-compatible; concurrent processes are safe because files are written atomically.
#ifndef SMD_CORE_SPECTRAL_BASIS_CACHE_H_
#define SMD_CORE_SPECTRAL_BASIS_CACHE_H_

#include <cstdint>
#include <string>

#include "absl/status/statusor.h"
#include "core/geometry/mesh.h"
#include "core/spectral/spectral_basis.h"

namespace smd {

class BasisCache {
 public:
  explicit BasisCache(std::string directory) : directory_(std::move(directory)) {}

  // Loads or computes (and stores) the basis of `mesh`'s topology at options.k.
  // `from_cache`, if not null, is set to whether a cached file served the request.
  // A cached file that fails its checksum is logged, ignored and replaced.
  absl::StatusOr<SpectralBasis> GetOrCompute(const Mesh& mesh, const EigenSolverOptions& options,
                                             bool* from_cache = nullptr) const;

  std::string PathFor(uint64_t topology_hash, int k) const;
  const std::string& directory() const { return directory_; }

 private:
  std::string directory_;
};

}  // namespace smd

#endif  // SMD_CORE_SPECTRAL_BASIS_CACHE_H_
