#include "core/motion/internal/arm_keys.h"

#include "core/motion/internal/curves.h"

namespace smd {
namespace motion_internal {

ArmAngles ArmKeys::At(float t) const {
  if (keys_.empty()) return {};
  if (t <= keys_.front().t) return keys_.front().a;
  if (t >= keys_.back().t) return keys_.back().a;
  size_t i = 1;
  while (keys_[i].t < t) ++i;
  const Key& k0 = keys_[i - 1];
  const Key& k1 = keys_[i];
  const float w = SmootherStep(k0.t, k1.t, t);
  const auto mix = [w](float a, float b) { return a + w * (b - a); };
  ArmAngles out;
  out.forward = mix(k0.a.forward, k1.a.forward);
  out.raise = mix(k0.a.raise, k1.a.raise);
  out.twist = mix(k0.a.twist, k1.a.twist);
  out.elbow = mix(k0.a.elbow, k1.a.elbow);
  out.trunk_yaw = mix(k0.a.trunk_yaw, k1.a.trunk_yaw);
  out.trunk_flex = mix(k0.a.trunk_flex, k1.a.trunk_flex);
  return out;
}

}  // namespace motion_internal
}  // namespace smd
