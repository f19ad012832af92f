// A parametric human body in SMPL's layout: a template mesh of fixed topology, a linear
// shape space, optional pose correctives, a skeleton regressed from the shaped mesh, and
// linear-blend-skinning weights. Every body source (smd's procedural body, SMPL/SMPL-H/
// SMPL-X .npz files, MakeHuman assets) becomes one of these.
//
//   SMD_ASSIGN_OR_RETURN(BodyModel body, LoadBodyModel("procedural.smdbody"));
//   SMD_RETURN_IF_ERROR(ValidateBodyModel(body));
//
// Units are metres, +Y up, the body facing +Z, its left side at +X (SMPL's convention).
#ifndef SMD_CORE_BODY_BODY_MODEL_H_
#define SMD_CORE_BODY_BODY_MODEL_H_

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "absl/status/status.h"
#include "core/geometry/mesh.h"

namespace smd {

// What one shape coefficient means, for docs, the CLI and sampling.
struct ShapeComponent {
  std::string name;         // e.g. "stature"
  std::string description;  // e.g. "overall height, 1.45 m at -2 to 2.05 m at +2"
  float min_value = -2.0f;  // the range over which the component is meaningful
  float max_value = 2.0f;
};

struct BodyModel {
  std::string id;  // identifies the model in bundles and datasets, e.g. "smd-procedural-v1"

  Vertices v_template;  // [N, 3] rest-pose (T-pose) template, metres
  Faces faces;          // [M, 3]
  // [N * 3, S]: row 3 * v + axis is the offset of vertex v along axis per unit of each
  // shape coefficient (SMPL's shapedirs [N, 3, S] flattened).
  Eigen::MatrixXf shapedirs;
  // [N * 3, 9 * (J - 1)] pose correctives (SMPL's posedirs flattened the same way), or
  // empty (0 columns) when the model has none. Driven by (R_j - I) of joints 1..J-1,
  // row-major 3x3, joint after joint.
  Eigen::MatrixXf posedirs;
  // [J, N], rows summing to 1: joint j = sum_v J_regressor(j, v) * shaped_vertex(v).
  Eigen::SparseMatrix<float, Eigen::RowMajor> j_regressor;
  Eigen::MatrixXf weights;  // [N, J], rows non-negative and summing to 1
  std::vector<int> parents;               // [J]; parents[0] == -1, parents[j] < j
  std::vector<std::string> joint_names;   // [J]
  // Left/right correspondence: mirror of vertex v is vertex_mirror[v] (reflection x -> -x);
  // an involution. Same for joints. Empty when the source provides none.
  std::vector<int> vertex_mirror;  // [N]
  std::vector<int> joint_mirror;   // [J]
  std::vector<ShapeComponent> shape_components;  // [S]

  int num_vertices() const { return static_cast<int>(v_template.rows()); }
  int num_joints() const { return static_cast<int>(parents.size()); }
  int num_shape_components() const { return static_cast<int>(shapedirs.cols()); }
  bool has_pose_correctives() const { return posedirs.cols() > 0; }
  Mesh TemplateMesh() const { return Mesh{v_template, faces}; }
};

// OK if every array has the sizes above, indices are in range, parents are topologically
// ordered, weight rows are non-negative and sum to 1, regressor rows sum to 1 (both
// within 1e-4), mirror
// maps (if present) are involutions, and every value is finite. Otherwise
// INVALID_ARGUMENT naming the field and the problem.
absl::Status ValidateBodyModel(const BodyModel& model);

// Shape coefficients drawn uniformly within each component's [min_value, max_value],
// portably (24 bits of std::mt19937 per value, not std::uniform_real_distribution, whose
// output differs between standard libraries): the same seed gives the same body everywhere.
Eigen::VectorXf RandomShape(const BodyModel& model, uint32_t seed);

}  // namespace smd

#endif  // SMD_CORE_BODY_BODY_MODEL_H_
