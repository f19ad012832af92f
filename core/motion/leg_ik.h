// Analytic two-bone inverse kinematics for a leg: where the knee goes when the ankle is
// moved to a target, keeping both bone lengths and the hip, with the knee bending the
// way it already bends. Used by foot locking (core/motion/foot_locking.h) to hold a
// planted foot still while the body travels on.
//
//   LegSolution s = SolveLeg({hip, knee, ankle}, ankle + correction, body_forward);
//   // s.knee, s.ankle: the new joints; s.thigh, s.shin: the bones' rotations
#ifndef SMD_CORE_MOTION_LEG_IK_H_
#define SMD_CORE_MOTION_LEG_IK_H_

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace smd {

struct LegJoints {
  Eigen::Vector3f hip, knee, ankle;
};

struct LegSolution {
  Eigen::Vector3f knee, ankle;
  // The minimal rotations taking the old thigh (knee - hip) and shin (ankle - knee)
  // directions to the new ones: a thigh point x goes to hip + thigh (x - hip), a shin
  // point to knee' + shin (x - knee).
  Eigen::Quaternionf thigh, shin;
  bool reached = true;  // false: the target was beyond the leg's reach (or too close to
                        // the hip); the ankle stops at the nearest reachable point on the
                        // line from the hip to the target
};

// The knee stays in the plane of the hip and the target, on the side of the line between
// them that it stuck out to from the old hip-ankle line; for a straight leg (no side) it
// goes to the `forward` side, the way knees bend. Deterministic; `forward` need not be unit length but must not be zero.
LegSolution SolveLeg(const LegJoints& leg, const Eigen::Vector3f& target,
                     const Eigen::Vector3f& forward);

}  // namespace smd

#endif  // SMD_CORE_MOTION_LEG_IK_H_
