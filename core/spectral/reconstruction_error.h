// How well k eigenvectors represent a mesh: per-vertex distance between the mesh and its
// k-coefficient reconstruction U_k U_k^T V (the paper's Figure 3, as numbers).
//
//   SMD_ASSIGN_OR_RETURN(std::vector<ReconstructionStats> table,
//                        ReconstructionTable(basis, mesh.vertices, {128, 256, 512}));
#ifndef SMD_CORE_SPECTRAL_RECONSTRUCTION_ERROR_H_
#define SMD_CORE_SPECTRAL_RECONSTRUCTION_ERROR_H_

#include <vector>

#include <Eigen/Core>

#include "absl/status/statusor.h"
#include "core/geometry/mesh.h"
#include "core/spectral/spectral_basis.h"

namespace smd {

struct ReconstructionStats {
  int k = 0;
  double mean = 0;  // per-vertex Euclidean error, in the mesh's units
  double p95 = 0;   // 95th percentile (nearest rank)
  double max = 0;
};

// Per-vertex error [N] of the reconstruction from the first k eigenvectors.
// INVALID_ARGUMENT unless vertices has N rows and 1 <= k <= basis.k().
absl::StatusOr<Eigen::VectorXf> PerVertexReconstructionError(const SpectralBasis& basis,
                                                             const Vertices& vertices, int k);

// One row per k in `ks` (each 1 <= k <= basis.k()), in the given order.
absl::StatusOr<std::vector<ReconstructionStats>> ReconstructionTable(const SpectralBasis& basis,
                                                                    const Vertices& vertices,
                                                                    const std::vector<int>& ks);

// Summary of an error vector.
ReconstructionStats SummarizeErrors(int k, const Eigen::VectorXf& errors);

}  // namespace smd

#endif  // SMD_CORE_SPECTRAL_RECONSTRUCTION_ERROR_H_
