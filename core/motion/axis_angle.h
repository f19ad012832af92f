// Conversions between a joint rotation as stored in a MotionClip (axis-angle: the axis
// scaled by the angle in radians) and a unit quaternion, in double precision, for code
// that composes clip rotations (retargeting, resampling).
//
//   Eigen::Quaterniond q = AxisAngleToQuaternion(clip.joint_rotations.block<1, 3>(f, 0)
//                                                    .transpose().cast<double>());
//   Eigen::Vector3d r = QuaternionToAxisAngle(q);
#ifndef SMD_CORE_MOTION_AXIS_ANGLE_H_
#define SMD_CORE_MOTION_AXIS_ANGLE_H_

#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace smd {

// Below 1e-12 rad, the first-order quaternion (1, v / 2), normalised.
inline Eigen::Quaterniond AxisAngleToQuaternion(const Eigen::Vector3d& v) {
  const double angle = v.norm();
  if (angle < 1e-12) return Eigen::Quaterniond(1, 0.5 * v.x(), 0.5 * v.y(), 0.5 * v.z()).normalized();
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, v / angle));
}

// The short way round: angle in [0, pi]. `q` must be a unit quaternion.
inline Eigen::Vector3d QuaternionToAxisAngle(Eigen::Quaterniond q) {
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  const double s = q.vec().norm();
  if (s < 1e-12) return 2.0 * q.vec();  // first-order: angle ~ 2 |xyz|
  return (2.0 * std::atan2(s, q.w()) / s) * q.vec();
}

}  // namespace smd

#endif  // SMD_CORE_MOTION_AXIS_ANGLE_H_
