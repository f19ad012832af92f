#include "core/motion/internal/stance.h"

#include <algorithm>
#include <cmath>

#include "core/motion/internal/curves.h"
#include "core/motion/internal/two_bone_ik.h"

namespace smd {
namespace motion_internal {

StanceFeet MakeStanceFeet(const Subject& s, const Eigen::Vector3f& origin, float yaw,
                          float spread, float stagger) {
  StanceFeet feet;
  feet.yaw = yaw;
  const Eigen::Quaternionf r = RotY(yaw);
  for (int k = 0; k < 2; ++k) {
    const float side = k == 0 ? 1.0f : -1.0f;
    Eigen::Vector3f local = s.rest[kLAnkle + k] - s.rest[kPelvis];
    local.x() += side * spread;
    local.z() += k == 0 ? stagger : 0.0f;
    local.y() = 0;
    feet.ankle[k] = origin + r * local + Eigen::Vector3f(0, s.ankle_height, 0);
  }
  return feet;
}

void PlantFeet(const Subject& s, const StanceFeet& feet, FramePose* pose) {
  for (int k = 0; k < 2; ++k) {
    SolveLegIk(s, kLHip + k, feet.ankle[k], RotY(feet.yaw), HeadingDirection(feet.yaw), pose);
  }
}

void RollFootAboutBall(const Subject& s, int k, const Eigen::Vector3f& flat_ankle, float yaw,
                       float pitch, Eigen::Vector3f* ankle, Eigen::Quaternionf* rotation) {
  const Eigen::Quaternionf heading = RotY(yaw);
  Eigen::Vector3f pivot = flat_ankle + heading * (s.rest[kLFoot + k] - s.rest[kLAnkle + k]);
  pivot.y() = 0.0f;
  *rotation = heading * RotX(pitch);
  *ankle = pivot + (*rotation * heading.conjugate()) * (flat_ankle - pivot);
}

float HeelRisePitch(const Subject& s, int k, float rise, float max_pitch) {
  // Rolling by p about the ball, a distance `lever` in front of the ankle, lifts the ankle
  // by at most lever * p; so p = rise / lever is the most a rise needs, and
  // max_pitch * (1 - exp(-x / max_pitch)) <= x saturates it smoothly.
  const Eigen::Vector3f ball = s.rest[kLFoot + k] - s.rest[kLAnkle + k];
  const float lever = std::max(0.05f, std::hypot(ball.x(), ball.z()));
  return max_pitch * (1.0f - std::exp(-std::max(rise, 0.0f) / (lever * max_pitch)));
}

float ReachableHeight(const Subject& s, int hip, const Eigen::Vector3f& pelvis_xz,
                      const Eigen::Quaternionf& root, const Eigen::Vector3f& ankle,
                      float extension) {
  const Eigen::Vector3f offset = root * (s.rest[hip] - s.rest[kPelvis]);
  const float reach = extension * LegReach(s, hip);
  const float dx = pelvis_xz.x() + offset.x() - ankle.x();
  const float dz = pelvis_xz.z() + offset.z() - ankle.z();
  const float h2 = reach * reach - dx * dx - dz * dz;
  return ankle.y() - offset.y() + std::sqrt(std::max(h2, 0.0f));
}

float SmoothMin(const float* x, int n, float k) {
  const float m = *std::min_element(x, x + n);
  float sum = 0;
  for (int i = 0; i < n; ++i) sum += std::exp(-(x[i] - m) / k);
  return m - k * std::log(sum);
}

void SetArm(int k, float forward, float raise, float twist, float elbow, FramePose* pose) {
  const float side = k == 0 ? 1.0f : -1.0f;
  // Left arm: hanging is -1.25 about Z from the T-pose; +Z raises it; -X swings forwards.
  // The mirror image flips the Y and Z components.
  pose->local[kLShoulder + k] =
      RotX(-forward) * RotZ(side * (raise - 1.25f)) * RotX(twist);
  pose->local[kLElbow + k] = RotY(-side * elbow);
}

float KnotCurve::At(float t) const {
  if (knots_.empty()) return 0;
  if (t <= knots_.front().t) return knots_.front().value;
  if (t >= knots_.back().t) return knots_.back().value;
  size_t i = 1;
  while (knots_[i].t < t) ++i;
  const Knot& a = knots_[i - 1];
  const Knot& b = knots_[i];
  if (b.t - a.t <= 0) return b.value;
  return Hermite(a.value, a.velocity, b.value, b.velocity, b.t - a.t, t - a.t);
}

}  // namespace motion_internal
}  // namespace smd
