#include "core/body/procedural_body.h"

#include <algorithm>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/body/internal/body_mesher.h"
#include "core/body/internal/body_sdf.h"
#include "core/body/internal/procedural_skeleton.h"
#include "core/body/internal/shape_space.h"
#include "core/body/internal/skinning.h"
#include "core/util/status_macros.h"

namespace smd {
namespace {

using body_internal::BodyMesh;
using Eigen::Vector3d;

// The template's stature, metres: the stature component is defined relative to it.
constexpr double kTemplateStature = 1.70;
constexpr int kDefaultTargetVertices = 7000;

// Scales heights so that the lowest vertex is at y = 0 and the highest at exactly
// kTemplateStature (the field's crown and soles land within a few millimetres of that;
// this makes the stature component's range exact). Applied to joints as well.
void CalibrateHeight(BodyMesh* mesh, std::vector<Vector3d>* joints) {
  double lo = mesh->positions[0].y(), hi = lo;
  for (const Vector3d& p : mesh->positions) {
    lo = std::min(lo, p.y());
    hi = std::max(hi, p.y());
  }
  const double scale = kTemplateStature / (hi - lo);
  for (Vector3d& p : mesh->positions) p.y() = (p.y() - lo) * scale;
  for (Vector3d& j : *joints) j.y() = (j.y() - lo) * scale;
}

}  // namespace

absl::StatusOr<BodyModel> BuildProceduralBody(const ProceduralBodyOptions& options) {
  if (options.target_vertices < 2000 || options.target_vertices > 50000) {
    return absl::InvalidArgumentError(absl::StrCat(
        "procedural body: target_vertices must be in [2000, 50000], got ",
        options.target_vertices));
  }
  const body_internal::BodySdf sdf;
  SMD_ASSIGN_OR_RETURN(BodyMesh mesh, body_internal::MeshBody(sdf, options.target_vertices));
  // Weights read the field, so they come before the mesh leaves the field's frame.
  const Eigen::MatrixXd weights = body_internal::ComputeSkinningWeights(sdf, mesh);
  std::vector<Vector3d> joints = body_internal::DesignedJointPositions();
  CalibrateHeight(&mesh, &joints);
  SMD_ASSIGN_OR_RETURN(const auto regressor,
                       body_internal::ComputeJointRegressor(mesh, weights, joints));
  const body_internal::ShapeSpace shape = body_internal::BuildShapeSpace(mesh, weights, joints);

  const int n = static_cast<int>(mesh.positions.size());
  BodyModel body;
  body.id = kProceduralBodyId;
  if (options.target_vertices != kDefaultTargetVertices) {
    absl::StrAppend(&body.id, "-n", options.target_vertices);  // a different topology
  }
  body.v_template.resize(n, 3);
  for (int v = 0; v < n; ++v) body.v_template.row(v) = mesh.positions[v].cast<float>().transpose();
  body.faces = mesh.faces;
  body.shapedirs = shape.shapedirs.cast<float>();
  body.posedirs.resize(3 * n, 0);
  body.j_regressor = regressor.cast<float>();
  body.weights = weights.cast<float>();
  body.parents = body_internal::JointParents();
  body.joint_names = body_internal::JointNames();
  body.vertex_mirror = mesh.mirror;
  body.joint_mirror = body_internal::JointMirror();
  body.shape_components = shape.components;
  SMD_RETURN_IF_ERROR(ValidateBodyModel(body));
  return body;
}

}  // namespace smd
