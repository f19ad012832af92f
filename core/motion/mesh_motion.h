// A motion as what a user gets back: world-space meshes per frame, with the regressed
// joints and the root trajectory, ready to export (core/export).
#ifndef SMD_CORE_MOTION_MESH_MOTION_H_
#define SMD_CORE_MOTION_MESH_MOTION_H_

#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/geometry/mesh.h"

namespace smd {

struct MeshMotion {
  using Rows = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  double fps = 20;
  Rows vertices;          // [F, N * 3] metres, world, +Y up
  Rows joints;            // [F, J * 3] regressed from the vertices
  Rows root_rotation;     // [F, 3] axis-angle of the root (pelvis)
  Rows root_translation;  // [F, 3] pelvis position (x, z start at 0)
  Faces faces;            // [M, 3]
  std::vector<int> parents;            // [J]
  std::vector<std::string> joint_names;  // [J]
  // [1, J * 3] the body's joints in its rest (T) pose, for skeletal exports (BVH); empty
  // when unknown.
  Rows rest_joints;

  int num_frames() const { return static_cast<int>(vertices.rows()); }
  int num_vertices() const { return static_cast<int>(vertices.cols() / 3); }
  int num_joints() const { return static_cast<int>(joints.cols() / 3); }
};

// Adds offsets[f] (metres) to every vertex and joint of frame f and to its root
// translation (when present): moving the whole body without changing its pose.
// REQUIRES: offsets.size() == motion->num_frames().
void ShiftFrames(const std::vector<Eigen::Vector3f>& offsets, MeshMotion* motion);

}  // namespace smd

#endif  // SMD_CORE_MOTION_MESH_MOTION_H_
