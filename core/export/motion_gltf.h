// A MeshMotion as a glTF 2.0 binary (.glb) that standard viewers (three.js, Blender,
// Khronos' sample viewer) play at the motion's fps:
//
//   one mesh whose base is frame 0, one morph target per frame (POSITION and NORMAL
//   deltas from frame 0), and an animation of the mesh's morph weights that selects
//   frame f at time f / fps, interpolated linearly between frames.
//
// Morph targets rather than one node per frame: one mesh keeps the file a single object
// in every viewer and linear weights give in-between frames at any playback rate. The
// asset's `extras` carry {"fps", "frames", "generator"}.
//
//   SMD_RETURN_IF_ERROR(WriteMotionGlb(motion, "walk.glb"));
#ifndef SMD_CORE_EXPORT_MOTION_GLTF_H_
#define SMD_CORE_EXPORT_MOTION_GLTF_H_

#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/motion/mesh_motion.h"

namespace smd {

// Writes atomically. INVALID_ARGUMENT for a motion without frames, vertices or faces,
// fps <= 0, or a face index out of range.
absl::Status WriteMotionGlb(const MeshMotion& motion, const std::string& path);

// Reads back what WriteMotionGlb wrote: fps, faces and per-frame vertices (base plus each
// frame's morph target). Not a general glTF importer. INVALID_ARGUMENT naming the file
// for anything else.
absl::StatusOr<MeshMotion> ReadMotionGlb(const std::string& path);

}  // namespace smd

#endif  // SMD_CORE_EXPORT_MOTION_GLTF_H_
