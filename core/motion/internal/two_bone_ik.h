// Analytic two-bone inverse kinematics for SMPL's legs (hip-knee-ankle): places the ankle
// at a target with the knee a pure hinge that bends one way, and orients the foot.
// Private to core/motion.
//
//   SolveLegIk(subject, kLHip, ankle_target, foot_rotation, pole, &pose);
#ifndef SMD_CORE_MOTION_INTERNAL_TWO_BONE_IK_H_
#define SMD_CORE_MOTION_INTERNAL_TWO_BONE_IK_H_

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/motion/internal/subject.h"

namespace smd {
namespace motion_internal {

// Maximum hip-to-ankle distance of a leg (metres): the straightened leg.
float LegReach(const Subject& subject, int hip);

// Sets pose->local[hip, knee, ankle] so that the ankle joint lands on `ankle_target`
// (world, metres), the knee bends about the thigh's lateral axis (+X rotation only, as
// the limits require) towards `pole` (world direction the kneecap should face), and the
// foot's global orientation is `foot_rotation`. pose->local[0] and pose->pelvis must
// already hold the root. If the target is out of reach the leg straightens towards it
// (the ankle then falls short); if too close, the knee bends at most 2.4 rad.
// `min_bend` (radians, in [0, 2.4]) is a lower bound on the knee flexion: a swing leg
// uses it to fold smoothly, the ankle then stopping short of the target on the line from
// the hip to it (nearer the hip, so higher above the ground under it).
// Returns the distance in metres by which the ankle misses the target (0 when reached).
// hip: kLHip or kRHip.
float SolveLegIk(const Subject& subject, int hip, const Eigen::Vector3f& ankle_target,
                 const Eigen::Quaternionf& foot_rotation, const Eigen::Vector3f& pole,
                 FramePose* pose, float min_bend = 0.0f);

}  // namespace motion_internal
}  // namespace smd

#endif  // SMD_CORE_MOTION_INTERNAL_TWO_BONE_IK_H_
