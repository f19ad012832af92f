#include "core/motion/mesh_motion.h"

namespace smd {

void ShiftFrames(const std::vector<Eigen::Vector3f>& offsets, MeshMotion* motion) {
  for (int f = 0; f < motion->num_frames(); ++f) {
    const Eigen::Vector3f& d = offsets[f];
    for (int v = 0; v < motion->num_vertices(); ++v) motion->vertices.row(f).segment<3>(3 * v) += d.transpose();
    for (int j = 0; j < motion->num_joints(); ++j) motion->joints.row(f).segment<3>(3 * j) += d.transpose();
    if (motion->root_translation.rows() == motion->num_frames()) {
      motion->root_translation.row(f) += d.transpose();
    }
  }
}

}  // namespace smd
