// Keyframed arm and trunk poses blended with C2 easing, for the gesture-like actions
// (throw, wave, kick's arms). Private to core/motion.
//
//   ArmKeys keys;
//   keys.Add(0.0f, {0, 0, 0, 0.15f});
//   ArmAngles a = keys.At(t);
#ifndef SMD_CORE_MOTION_INTERNAL_ARM_KEYS_H_
#define SMD_CORE_MOTION_INTERNAL_ARM_KEYS_H_

#include <vector>

namespace smd {
namespace motion_internal {

// The four angles of SetArm (stance.h) plus a trunk yaw and flexion, radians.
struct ArmAngles {
  float forward = 0, raise = 0, twist = 0, elbow = 0.15f;
  float trunk_yaw = 0, trunk_flex = 0;
};

// Keys at increasing times; between two keys each angle eases with SmootherStep (zero
// velocity at every key), before the first and after the last it is held.
class ArmKeys {
 public:
  void Add(float t, const ArmAngles& a) { keys_.push_back({t, a}); }
  ArmAngles At(float t) const;

 private:
  struct Key {
    float t;
    ArmAngles a;
  };
  std::vector<Key> keys_;
};

}  // namespace motion_internal
}  // namespace smd

#endif  // SMD_CORE_MOTION_INTERNAL_ARM_KEYS_H_
