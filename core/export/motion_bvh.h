// A MeshMotion's skeleton as BVH, for animation tools and game engines that retarget
// skeletal motion: the joints regressed from the generated meshes, with per-frame joint
// rotations solved from them.
//
//   SMD_RETURN_IF_ERROR(WriteMotionBvh(motion, "walk.bvh"));
//
// The skeleton is the body model's (motion.parents, motion.joint_names). Its rest pose is
// motion.rest_joints (the body's T-pose) when present, else frame 0; each bone's length
// is its mean over the frames. Units are centimetres, +Y up, the root carries
// Xposition Yposition Zposition and every joint Zrotation Xrotation Yrotation. Leaves get
// an End Site 5 cm beyond them along their bone.
//
// How rotations are solved, frame by frame from the root down: a joint with two or more
// children turns so that its rest bones best match the directions to them (Kabsch); a
// joint with one child swings by the smallest rotation that aims its bone at it (keeping
// the parent's twist); a leaf keeps its parent's orientation. Each aim is taken from the
// BVH's own reconstructed joint position, so only bone-length changes (joints regressed
// from a deforming mesh are not rigid) remain as error, without accumulating down chains.
#ifndef SMD_CORE_EXPORT_MOTION_BVH_H_
#define SMD_CORE_EXPORT_MOTION_BVH_H_

#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/motion/bvh.h"
#include "core/motion/mesh_motion.h"

namespace smd {

// INVALID_ARGUMENT if the motion has no frames or joints, parents or joint_names do not
// match the joint count, a parent does not come before its child, or fps <= 0.
absl::StatusOr<BvhMotion> MotionToBvh(const MeshMotion& motion);

// MotionToBvh, written atomically (core/motion/bvh_writer.h).
absl::Status WriteMotionBvh(const MeshMotion& motion, const std::string& path);

}  // namespace smd

#endif  // SMD_CORE_EXPORT_MOTION_BVH_H_
