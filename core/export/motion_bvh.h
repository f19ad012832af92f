// A MeshMotion's skeleton as BVH, for animation tools and game engines that retarget
// skeletal motion: the joints regressed from the generated meshes, with per-frame joint
// rotations solved from them.
//
//   SMD_RETURN_IF_ERROR(WriteMotionBvh(motion, "walk.bvh"));
//
// The skeleton is the body model's (motion.parents, motion.joint_names). Its rest pose
// (OFFSETs) is motion.rest_joints (the body's T-pose) when present, else frame 0, with
// each bone at its mean length over the frames. Units are centimetres, +Y up. Every joint
// has the channels Xposition Yposition Zposition Zrotation Xrotation Yrotation. The
// rotations are solved frame by frame from the root down: a joint with two or more
// children turns so that its rest bones best match the directions to them (Kabsch); a
// joint with one child swings by the smallest rotation that aims its bone at it (keeping
// the parent's twist); a leaf keeps its parent's orientation. The positions carry each
// joint exactly where the motion has it, because a generated mesh is not rigid: its
// regressed bones change length by up to a few cm between frames. Tools that play only
// rotations get the rest skeleton's mean bone lengths instead. Leaves get an End Site
// 5 cm beyond them along their bone.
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
