// The graph Fourier transform on Eigen matrices (paper Eq. 1-2): coefficients C = U^T V,
// meshes V ~= U C. For tensors on any device see tensor_transform.h.
//
//   SMD_ASSIGN_OR_RETURN(Coefficients c, SpectralForward(basis, mesh.vertices));
//   SMD_ASSIGN_OR_RETURN(Vertices v, SpectralInverse(basis, c));  // the k-compressed mesh
//
// Batches hold one frame per row, packed like [F, N, 3] (or [F, k, 3]) in memory, and
// are transformed with one matrix product for the whole batch.
#ifndef SMD_CORE_SPECTRAL_TRANSFORM_H_
#define SMD_CORE_SPECTRAL_TRANSFORM_H_

#include <Eigen/Core>

#include "absl/status/statusor.h"
#include "core/geometry/mesh.h"
#include "core/spectral/spectral_basis.h"

namespace smd {

using Coefficients = Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>;  // [k, 3]
using FrameBatch = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// vertices: [N, 3] -> [k, 3]. INVALID_ARGUMENT unless vertices.rows() == N.
absl::StatusOr<Coefficients> SpectralForward(const SpectralBasis& basis, const Vertices& vertices);

// coefficients: [k', 3] with k' <= k (the first k' eigenvectors are used: a lower level
// of detail) -> [N, 3]. INVALID_ARGUMENT if k' > k.
absl::StatusOr<Vertices> SpectralInverse(const SpectralBasis& basis,
                                         const Coefficients& coefficients);

// frames: [F, N * 3] -> [F, k * 3].
absl::StatusOr<FrameBatch> SpectralForwardFrames(const SpectralBasis& basis,
                                                 const FrameBatch& frames);

// coefficients: [F, k' * 3], k' <= k -> [F, N * 3].
absl::StatusOr<FrameBatch> SpectralInverseFrames(const SpectralBasis& basis,
                                                 const FrameBatch& coefficients);

}  // namespace smd

#endif  // SMD_CORE_SPECTRAL_TRANSFORM_H_
