// Biovision Hierarchy (BVH) motion files: a joint hierarchy with offsets and channels,
// then one line of channel values per frame.
//
//   SMD_ASSIGN_OR_RETURN(BvhMotion clip, ReadBvh("02_01.bvh"));
//   clip = DropFirstFrames(clip, 1);            // CMU conversions start with a T-pose
//   clip = ResampleBvh(clip, /*fps=*/20.0);
//   std::vector<Eigen::Vector3d> joints = BvhGlobalPositions(clip, /*frame=*/0);
//
// Any channel order is accepted; rotations compose in the order listed (the file's
// "Zrotation Xrotation Yrotation" means R = Rz * Rx * Ry), the usual BVH convention.
// End Sites become joints without channels named "<parent>_end".
#ifndef SMD_CORE_MOTION_BVH_H_
#define SMD_CORE_MOTION_BVH_H_

#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace smd {

enum class BvhChannel { kXposition, kYposition, kZposition, kXrotation, kYrotation, kZrotation };

struct BvhJoint {
  std::string name;
  int parent = -1;                  // index into BvhMotion::joints; -1 for the root
  Eigen::Vector3d offset{0, 0, 0};  // from the parent, in file units
  std::vector<BvhChannel> channels;
  int first_channel = 0;            // column of channels[0] in BvhMotion::values
  bool end_site = false;
};

struct BvhMotion {
  std::vector<BvhJoint> joints;  // parents before children
  double frame_time = 0;         // seconds
  Eigen::MatrixXd values;        // [frames, channels]; rotations in degrees

  int num_frames() const { return static_cast<int>(values.rows()); }
  double fps() const { return frame_time > 0 ? 1.0 / frame_time : 0.0; }
  // Index of the joint called `name`, or -1.
  int FindJoint(absl::string_view name) const;
};

// Parses BVH text; `source` names it in "file:line: problem" errors (INVALID_ARGUMENT):
// unknown keywords, unbalanced braces, bad channel names or counts, malformed or
// non-finite numbers, a frame line with the wrong number of values, a frame count that
// disagrees with the data, a frame time outside (0, 10] s, joints nested over 256 deep.
absl::StatusOr<BvhMotion> ParseBvh(absl::string_view text, absl::string_view source);
absl::StatusOr<BvhMotion> ReadBvh(const std::string& path);

// The joint's local rotation at `frame` (identity for joints without rotation channels).
Eigen::Quaterniond BvhLocalRotation(const BvhMotion& motion, int frame, int joint);
// The joint's local translation at `frame`: its offset, replaced per axis by position
// channels where the joint has them (usually only the root).
Eigen::Vector3d BvhLocalTranslation(const BvhMotion& motion, int frame, int joint);
// World positions of every joint (file units) at `frame`, by forward kinematics.
std::vector<Eigen::Vector3d> BvhGlobalPositions(const BvhMotion& motion, int frame);
// World rotations of every joint at `frame`.
std::vector<Eigen::Quaterniond> BvhGlobalRotations(const BvhMotion& motion, int frame);

// Removes the first `count` frames (e.g. the T-pose CMU conversions prepend).
// REQUIRES: count < motion.num_frames().
BvhMotion DropFirstFrames(const BvhMotion& motion, int count);

// Resamples to `fps` over the same duration: positions interpolate linearly, rotations by
// quaternion slerp, re-encoded in each joint's channel order.
// REQUIRES: fps > 0 and motion.num_frames() >= 1.
BvhMotion ResampleBvh(const BvhMotion& motion, double fps);

}  // namespace smd

#endif  // SMD_CORE_MOTION_BVH_H_
