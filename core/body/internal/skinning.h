// Skinning weights and the joint regressor of the procedural body. Private to core/body.
//
//   Eigen::MatrixXd w = ComputeSkinningWeights(sdf, mesh);          // [N, 24]
//   SMD_ASSIGN_OR_RETURN(auto reg, ComputeJointRegressor(positions, mirror, canonical,
//                                                        w, joints));  // [24, N]
#ifndef SMD_CORE_BODY_INTERNAL_SKINNING_H_
#define SMD_CORE_BODY_INTERNAL_SKINNING_H_

#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "absl/status/statusor.h"
#include "core/body/internal/body_mesher.h"
#include "core/body/internal/body_sdf.h"

namespace smd {
namespace body_internal {

// [N, 24] weights: a softmax over the joints of minus each joint's part field (so a
// vertex follows the flesh it lies on, and never a part more than ~10 cm away), then
// a few steps of one-ring diffusion for smoothness, pruned below 1e-3 and renormalised.
// Rows are non-negative and sum to 1; mirror vertices carry mirrored joints' weights.
// `mesh` positions are in the field's frame.
Eigen::MatrixXd ComputeSkinningWeights(const BodySdf& sdf, const BodyMesh& mesh);

// [24, N] regressor: for each joint, non-negative weights summing to 1 over the surface
// vertices near it (on its own and adjacent bones) whose weighted mean is exactly
// `joints[j]` (maximum-entropy weights under a smooth distance prior), so the regressed
// skeleton of the template is the designed one and moves with the shaped surface.
// Mirror joints' rows are mirrored. Fails with INTERNAL if some joint is not enclosed by
// the vertices around it.
absl::StatusOr<Eigen::SparseMatrix<double, Eigen::RowMajor>> ComputeJointRegressor(
    const BodyMesh& mesh, const Eigen::MatrixXd& weights,
    const std::vector<Eigen::Vector3d>& joints);

}  // namespace body_internal
}  // namespace smd

#endif  // SMD_CORE_BODY_INTERNAL_SKINNING_H_
