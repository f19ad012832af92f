// The ground-plane path of a travelling motion (walk, run, crawl): speed profile with
// optional start from standing and stop, heading with a smooth turn, and the integrated
// position, sampled finely beyond both ends of the clip so that footsteps planned before
// or after it are defined. Private to core/motion.
//
//   GroundPath path = BuildGroundPath(variation, /*duration=*/4, /*top_speed=*/1.4f);
//   Eigen::Vector3f p = path.Position(1.5f);  // metres, y = 0
#ifndef SMD_CORE_MOTION_INTERNAL_GROUND_PATH_H_
#define SMD_CORE_MOTION_INTERNAL_GROUND_PATH_H_

#include <vector>

#include <Eigen/Core>

#include "core/motion/procedural_motion.h"

namespace smd {
namespace motion_internal {

class GroundPath {
 public:
  // Speed ramps (SmootherStep) take `ramp_seconds`; the stop ends 0.4 s before the clip.
  GroundPath(const MotionVariation& v, float duration, float top_speed, float ramp_seconds);

  Eigen::Vector3f Position(float t) const;  // metres on y = 0; Position(0) = origin
  float Heading(float t) const;             // radians about +Y
  float Speed(float t) const;               // m/s
  float SpeedRatio(float t) const { return top_speed_ > 0 ? Speed(t) / top_speed_ : 0; }
  float top_speed() const { return top_speed_; }

 private:
  float start_, step_;  // time of sample 0 and sample spacing, seconds
  float duration_, top_speed_, ramp_;
  MotionVariation v_;
  std::vector<Eigen::Vector3f> positions_;
};

}  // namespace motion_internal
}  // namespace smd

#endif  // SMD_CORE_MOTION_INTERNAL_GROUND_PATH_H_
