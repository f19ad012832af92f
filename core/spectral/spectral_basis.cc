#include "core/spectral/spectral_basis.h"

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/geometry/topology.h"
#include "core/spectral/laplacian.h"
#include "core/util/status_macros.h"

namespace smd {

SpectralBasis SpectralBasis::Truncated(int k) const {
  SpectralBasis out;
  out.num_vertices = num_vertices;
  out.topology_hash = topology_hash;
  out.eigenvalues = eigenvalues.head(k);
  out.vectors = vectors.leftCols(k);
  return out;
}

absl::StatusOr<SpectralBasis> ComputeSpectralBasis(const Mesh& mesh,
                                                   const EigenSolverOptions& options) {
  SMD_RETURN_IF_ERROR(ValidateMesh(mesh, "spectral basis mesh"));
  const Eigen::SparseMatrix<double> laplacian = GraphLaplacian(mesh.faces, mesh.num_vertices());
  SMD_ASSIGN_OR_RETURN(Eigenpairs pairs, SmallestEigenpairs(laplacian, options));
  SpectralBasis basis;
  basis.num_vertices = mesh.num_vertices();
  basis.topology_hash = TopologyHash(mesh.faces, mesh.num_vertices());
  basis.eigenvalues = std::move(pairs.values);
  basis.vectors = pairs.vectors.cast<float>();
  return basis;
}

absl::Status CheckBasisMatchesMesh(const SpectralBasis& basis, const Mesh& mesh) {
  const uint64_t hash = TopologyHash(mesh.faces, mesh.num_vertices());
  if (basis.num_vertices != mesh.num_vertices() || basis.topology_hash != hash) {
    return absl::FailedPreconditionError(absl::StrFormat(
        "spectral basis is for another topology: basis has %d vertices, topology %016x; "
        "mesh has %d vertices, topology %016x",
        basis.num_vertices, basis.topology_hash, mesh.num_vertices(), hash));
  }
  return absl::OkStatus();
}

}  // namespace smd
