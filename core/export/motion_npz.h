// A MeshMotion as NumPy .npz, for Python pipelines:
//
//   vertices [F, N, 3] f4 · joints [F, J, 3] f4 · root_rotation [F, 3] f4 ·
//   root_translation [F, 3] f4 · faces [M, 3] i4 · parents [J] i4 · joint_names [J] <U ·
//   fps [] f8
//
//   np.load("walk.npz")["vertices"][0]   # the first frame's mesh
#ifndef SMD_CORE_EXPORT_MOTION_NPZ_H_
#define SMD_CORE_EXPORT_MOTION_NPZ_H_

#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/motion/mesh_motion.h"

namespace smd {

// Written atomically, compressed.
absl::Status WriteMotionNpz(const MeshMotion& motion, const std::string& path);
// Reads what WriteMotionNpz wrote; INVALID_ARGUMENT naming the file and the array when
// one is missing or has the wrong shape.
absl::StatusOr<MeshMotion> ReadMotionNpz(const std::string& path);

}  // namespace smd

#endif  // SMD_CORE_EXPORT_MOTION_NPZ_H_
