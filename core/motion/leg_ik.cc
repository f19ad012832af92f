#include "core/motion/leg_ik.h"

#include <algorithm>
#include <cmath>

namespace smd {
namespace {

// The unit part of v perpendicular to the unit vector u, or zero when v is (nearly)
// along u.
Eigen::Vector3f Perpendicular(const Eigen::Vector3f& v, const Eigen::Vector3f& u) {
  const Eigen::Vector3f p = v - v.dot(u) * u;
  const float n = p.norm();
  return n > 1e-6f * std::max(v.norm(), 1e-6f) ? Eigen::Vector3f(p / n) : Eigen::Vector3f::Zero();
}

}  // namespace

LegSolution SolveLeg(const LegJoints& leg, const Eigen::Vector3f& target,
                     const Eigen::Vector3f& forward) {
  const Eigen::Vector3f& hip = leg.hip;
  const float thigh = (leg.knee - hip).norm(), shin = (leg.ankle - leg.knee).norm();
  Eigen::Vector3f to_target = target - hip;
  float distance = to_target.norm();
  LegSolution s;
  if (thigh < 1e-6f || shin < 1e-6f) {  // a degenerate leg cannot bend: leave it
    s.knee = leg.knee;
    s.ankle = leg.ankle;
    s.thigh = s.shin = Eigen::Quaternionf::Identity();
    s.reached = false;
    return s;
  }
  const Eigen::Vector3f u = distance > 1e-6f ? Eigen::Vector3f(to_target / distance)
                                             : Eigen::Vector3f((leg.ankle - hip).normalized());
  // Fully stretched or fully folded legs have no knee angle to solve for: keep a sliver
  // of bend so that the knee's side stays defined from frame to frame.
  const float longest = 0.999f * (thigh + shin), shortest = 1.001f * std::abs(thigh - shin) + 1e-4f;
  if (distance > longest || distance < shortest) {
    s.reached = false;
    distance = std::clamp(distance, shortest, longest);
  }
  // The knee's side: where it points off the old hip-ankle line (measured against the new
  // line it could have crossed over when the foot moved forward).
  const Eigen::Vector3f old_line = leg.ankle - hip;
  Eigen::Vector3f side = old_line.norm() > 1e-6f ? Perpendicular(leg.knee - hip, old_line.normalized())
                                                 : Eigen::Vector3f::Zero();
  if (side.isZero()) side = forward;
  side = Perpendicular(side, u);
  if (side.isZero()) side = Perpendicular(forward, u);
  if (side.isZero()) side = Perpendicular(Eigen::Vector3f::UnitX(), u);  // forward along the leg
  // Law of cosines: the angle at the hip between the thigh and the hip-ankle line.
  const float cos_hip = std::clamp(
      (thigh * thigh + distance * distance - shin * shin) / (2 * thigh * distance), -1.0f, 1.0f);
  const float sin_hip = std::sqrt(std::max(0.0f, 1 - cos_hip * cos_hip));
  s.knee = hip + thigh * (cos_hip * u + sin_hip * side);
  s.ankle = hip + distance * u;
  s.thigh = Eigen::Quaternionf::FromTwoVectors(leg.knee - hip, s.knee - hip);
  s.shin = Eigen::Quaternionf::FromTwoVectors(leg.ankle - leg.knee, s.ankle - s.knee);
  return s;
}

}  // namespace smd
