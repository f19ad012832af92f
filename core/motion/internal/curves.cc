#include "core/motion/internal/curves.h"

#include <algorithm>
#include <cmath>

namespace smd {
namespace motion_internal {

float SmootherStep(float a, float b, float t) {
  const float s = std::clamp((t - a) / (b - a), 0.0f, 1.0f);
  return s * s * s * (s * (s * 6.0f - 15.0f) + 10.0f);
}

float Window(float a, float b, float ramp, float t) {
  if (b - a <= 2.0f * ramp) ramp = 0.5f * (b - a);
  if (ramp <= 0.0f) return 0.0f;
  return SmootherStep(a, a + ramp, t) * (1.0f - SmootherStep(b - ramp, b, t));
}

float Hermite(float p0, float v0, float p1, float v1, float duration, float t) {
  const float s = std::clamp(t / duration, 0.0f, 1.0f);
  const float s2 = s * s, s3 = s2 * s;
  return (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * v0 * duration +
         (-2 * s3 + 3 * s2) * p1 + (s3 - s2) * v1 * duration;
}

float LiftProfile(float s) {
  if (s <= 0.0f || s >= 1.0f) return 0.0f;
  const float v = std::sin(kPi * s);
  return v * v;
}

Eigen::Vector3f ToAxisAngle(const Eigen::Quaternionf& q_in) {
  Eigen::Quaternionf q = q_in.normalized();
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  const Eigen::Vector3f v = q.vec();
  const float s = v.norm();
  if (s < 1e-7f) return 2.0f * v;  // small-angle limit: angle ~ 2 |v|
  const float angle = 2.0f * std::atan2(s, q.w());
  return v * (angle / s);
}

}  // namespace motion_internal
}  // namespace smd
