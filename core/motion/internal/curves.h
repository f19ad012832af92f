// Small scalar curve and rotation helpers for the procedural motion generators: C1/C2
// easing, cubic Hermite segments, elementary rotations. Private to core/motion.
//
//   float w = motion_internal::SmootherStep(0.2f, 0.8f, t);   // 0 -> 1, C2
//   Eigen::Quaternionf q = motion_internal::RotX(0.3f);       // radians
#ifndef SMD_CORE_MOTION_INTERNAL_CURVES_H_
#define SMD_CORE_MOTION_INTERNAL_CURVES_H_

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace smd {
namespace motion_internal {

inline constexpr float kPi = 3.14159265358979f;
inline constexpr float kGravity = 9.81f;  // m/s^2

// 0 for t <= a, 1 for t >= b, a C2 quintic in between (zero velocity and acceleration at
// both ends, so blends built from it never pop). REQUIRES: a < b.
float SmootherStep(float a, float b, float t);

// A bump that is 0 outside [a, b], 1 in [a + ramp, b - ramp], with SmootherStep ramps.
float Window(float a, float b, float ramp, float t);

// Cubic Hermite from (p0, velocity v0) at time 0 to (p1, v1) at time `duration`,
// evaluated at `t` in [0, duration]; velocities in units per second.
float Hermite(float p0, float v0, float p1, float v1, float duration, float t);

// sin^2(pi s) for s in [0, 1], else 0: a lift profile with zero velocity at both ends.
float LiftProfile(float s);

inline Eigen::Quaternionf RotX(float a) {
  return Eigen::Quaternionf(Eigen::AngleAxisf(a, Eigen::Vector3f::UnitX()));
}
inline Eigen::Quaternionf RotY(float a) {
  return Eigen::Quaternionf(Eigen::AngleAxisf(a, Eigen::Vector3f::UnitY()));
}
inline Eigen::Quaternionf RotZ(float a) {
  return Eigen::Quaternionf(Eigen::AngleAxisf(a, Eigen::Vector3f::UnitZ()));
}

// Axis-angle (radians) of q, with the angle in [0, pi].
Eigen::Vector3f ToAxisAngle(const Eigen::Quaternionf& q);

// Unit ground-plane direction of heading `yaw` (radians about +Y, 0 = +Z, +pi/2 = +X,
// i.e. positive yaw turns the body to its left).
inline Eigen::Vector3f HeadingDirection(float yaw) {
  return Eigen::Vector3f(std::sin(yaw), 0.0f, std::cos(yaw));
}

}  // namespace motion_internal
}  // namespace smd

#endif  // SMD_CORE_MOTION_INTERNAL_CURVES_H_
