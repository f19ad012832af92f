// A mesh topology's spectral basis: the k eigenvectors of its graph Laplacian with the
// smallest eigenvalues (paper §3.2). Coefficients are C = U^T V and meshes V ~= U C.
//
//   SMD_ASSIGN_OR_RETURN(SpectralBasis basis, ComputeSpectralBasis(mesh, {.k = 1024}));
//   Coefficients c = SpectralForward(basis, mesh.vertices);   // see transform.h
#ifndef SMD_CORE_SPECTRAL_SPECTRAL_BASIS_H_
#define SMD_CORE_SPECTRAL_SPECTRAL_BASIS_H_

#include <cstdint>

#include <Eigen/Core>

#include "absl/status/statusor.h"
#include "core/geometry/mesh.h"
#include "core/spectral/eigensolver.h"

namespace smd {

struct SpectralBasis {
  int num_vertices = 0;
  uint64_t topology_hash = 0;  // TopologyHash of the faces the basis was computed on
  Eigen::VectorXd eigenvalues;  // [k], ascending
  // [N, k] float32, column j the eigenvector of eigenvalues(j): float32 is the precision
  // the model works in, and halves the memory and file size of a k = 1024 basis.
  Eigen::MatrixXf vectors;

  int k() const { return static_cast<int>(eigenvalues.size()); }

  // The first `k` eigenpairs: a basis at k' < k is a prefix, as eigenpairs are sorted.
  // REQUIRES: 1 <= k <= this->k().
  SpectralBasis Truncated(int k) const;
};

// Validates the mesh, builds its Laplacian and solves for `options.k` eigenpairs.
// INVALID_ARGUMENT for a bad mesh or k; INTERNAL if the solver fails.
absl::StatusOr<SpectralBasis> ComputeSpectralBasis(const Mesh& mesh,
                                                   const EigenSolverOptions& options);

// OK if `basis` was computed on `mesh`'s topology; FAILED_PRECONDITION otherwise.
absl::Status CheckBasisMatchesMesh(const SpectralBasis& basis, const Mesh& mesh);

}  // namespace smd

#endif  // SMD_CORE_SPECTRAL_SPECTRAL_BASIS_H_
