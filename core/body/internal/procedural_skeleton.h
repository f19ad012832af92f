// The designed skeleton of smd's procedural body: SMPL's 24 joints (names, order,
// parents, left/right pairs) at positions chosen for a neutral adult of 1.70 m standing
// in a T-pose on the ground plane y = 0. Private to core/body.
//
//   const std::vector<Eigen::Vector3d> joints = DesignedJointPositions();
//   Eigen::Vector3d knee = joints[kLeftKnee];
//
// Units are metres, +Y up, facing +Z, the body's left side at +X.
#ifndef SMD_CORE_BODY_INTERNAL_PROCEDURAL_SKELETON_H_
#define SMD_CORE_BODY_INTERNAL_PROCEDURAL_SKELETON_H_

#include <string>
#include <vector>

#include <Eigen/Core>

namespace smd {
namespace body_internal {

// SMPL's joint order.
enum JointId : int {
  kPelvis = 0, kLeftHip, kRightHip, kSpine1, kLeftKnee, kRightKnee, kSpine2,
  kLeftAnkle, kRightAnkle, kSpine3, kLeftFoot, kRightFoot, kNeck, kLeftCollar,
  kRightCollar, kHead, kLeftShoulder, kRightShoulder, kLeftElbow, kRightElbow,
  kLeftWrist, kRightWrist, kLeftHand, kRightHand,
  kNumJoints
};

const std::vector<std::string>& JointNames();  // [24], SMPL's names
const std::vector<int>& JointParents();        // [24], SMPL's kinematic tree
const std::vector<int>& JointMirror();         // [24], left_* <-> right_*, others fixed

// [24] joint centres of the neutral body before calibration to exactly 1.70 m.
std::vector<Eigen::Vector3d> DesignedJointPositions();

// [24] the far end of each joint's bone: its main child joint, or for the leaves (head,
// toes, hands) the top of the head, the toe tip and the fingertip. Bone j runs from
// joints[j] to BoneEnds(joints)[j]; its direction is the local "along" axis for skinning
// and shape deformations.
std::vector<Eigen::Vector3d> BoneEnds(const std::vector<Eigen::Vector3d>& joints);

// Reflection through the sagittal plane x = 0.
inline Eigen::Vector3d ReflectX(const Eigen::Vector3d& p) { return {-p.x(), p.y(), p.z()}; }

}  // namespace body_internal
}  // namespace smd

#endif  // SMD_CORE_BODY_INTERNAL_PROCEDURAL_SKELETON_H_
