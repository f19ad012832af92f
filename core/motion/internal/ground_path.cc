#include "core/motion/internal/ground_path.h"

#include <algorithm>
#include <cmath>

#include "core/motion/internal/curves.h"

namespace smd {
namespace motion_internal {
namespace {
constexpr float kMargin = 3.0f;      // seconds sampled before 0 and after the end
constexpr float kSampleStep = 0.005f;  // seconds: 200 Hz, far finer than any frame rate
}  // namespace

GroundPath::GroundPath(const MotionVariation& v, float duration, float top_speed,
                       float ramp_seconds)
    : start_(-kMargin), step_(kSampleStep), duration_(duration), top_speed_(top_speed),
      ramp_(ramp_seconds), v_(v) {
  const int n = static_cast<int>(std::ceil((duration + 2 * kMargin) / step_)) + 2;
  positions_.resize(n);
  // Midpoint integration of speed x heading direction, then shifted so Position(0) = 0.
  Eigen::Vector3f p = Eigen::Vector3f::Zero();
  positions_[0] = p;
  for (int i = 1; i < n; ++i) {
    const float tm = start_ + (i - 0.5f) * step_;
    p += step_ * Speed(tm) * HeadingDirection(Heading(tm));
    positions_[i] = p;
  }
  const Eigen::Vector3f origin = Position(0.0f);
  for (Eigen::Vector3f& q : positions_) q -= origin;
}

Eigen::Vector3f GroundPath::Position(float t) const {
  const float x = std::clamp((t - start_) / step_, 0.0f, positions_.size() - 1.001f);
  const int i = static_cast<int>(x);
  const float a = x - i;
  return (1 - a) * positions_[i] + a * positions_[i + 1];
}

float GroundPath::Heading(float t) const {
  return v_.initial_heading +
         v_.turn * SmootherStep(v_.turn_start * duration_, v_.turn_end * duration_, t);
}

float GroundPath::Speed(float t) const {
  float s = top_speed_;
  if (v_.start_from_rest) s *= SmootherStep(0.1f, 0.1f + ramp_, t);
  if (v_.stop_at_end) s *= 1.0f - SmootherStep(duration_ - 0.4f - ramp_, duration_ - 0.4f, t);
  return s;
}

}  // namespace motion_internal
}  // namespace smd
