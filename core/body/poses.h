// Named poses for SMPL's 24-joint skeleton (joint order and axes as in SMPL: +Y up, the
// body facing +Z, its left at +X; each joint's rotation is axis-angle in its parent's
// frame, joint 0 the global orientation), joint limits, seeded random poses and pose files.
//
//   BodyPose a = APose();                       // shoulders lowered by 43 degrees
//   BodyPose r = RandomPose(/*seed=*/7);        // within SmplJointLimits()
//   SMD_ASSIGN_OR_RETURN(BodyPose p, ReadPoseFile("wave.json", /*num_joints=*/24));
//
// Pose file (JSON): {"pose": [[x, y, z], ... one per joint], "translation": [x, y, z]}
// with axis-angle in radians and the optional translation in metres.
#ifndef SMD_CORE_BODY_POSES_H_
#define SMD_CORE_BODY_POSES_H_

#include <array>
#include <cstdint>
#include <string>

#include <Eigen/Core>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace smd {

// [J, 3] axis-angle rotations, radians, one row per joint.
using JointRotations = Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>;

struct BodyPose {
  JointRotations rotations;                               // [J, 3]
  Eigen::Vector3f translation = Eigen::Vector3f::Zero();  // metres
};

inline constexpr int kSmplNumJoints = 24;

// SMPL's joint names in SMPL's order: "pelvis", "left_hip", ..., "right_hand".
const std::array<const char*, kSmplNumJoints>& SmplJointNames();

// SMPL's left/right joint pairs as a map: the mirror of joint j is SmplJointMirror()[j].
const std::array<int, kSmplNumJoints>& SmplJointMirror();

// Per joint, the range [min, max] of each axis-angle component, radians. Moderate,
// everyday ranges rather than anatomical extremes: knees bend only backwards (foot to
// -Z, +X rotation), elbows only forwards (left: -Y, right: +Y), the spine a little.
// Left and right limits are mirror images ((x, y, z) -> (x, -y, -z)).
struct JointLimit {
  Eigen::Vector3f min;
  Eigen::Vector3f max;
};
const std::array<JointLimit, kSmplNumJoints>& SmplJointLimits();

// All rotations zero: SMPL's rest pose, arms along +-X. REQUIRES: num_joints >= 1.
BodyPose TPose(int num_joints = kSmplNumJoints);

// The T-pose with the arms lowered 43 degrees at the shoulders (the usual scanning and
// rigging "A-pose").
BodyPose APose();

// A pose drawn uniformly within SmplJointLimits(), deterministic per seed on every
// platform (mt19937 bits, not std:: distributions, whose algorithms vary by library).
BodyPose RandomPose(uint32_t seed);

// Parses pose JSON (format above). INVALID_ARGUMENT whose message starts with `source`
// and names the field ("pose", "pose[3]", "translation") if the JSON is malformed, the
// pose does not have `num_joints` rows of 3 numbers, or a value is not finite.
absl::StatusOr<BodyPose> ParsePose(absl::string_view json_text, absl::string_view source,
                                   int num_joints);

// Reads and parses a pose file; NOT_FOUND if it does not exist.
absl::StatusOr<BodyPose> ReadPoseFile(const std::string& path, int num_joints);

}  // namespace smd

#endif  // SMD_CORE_BODY_POSES_H_
