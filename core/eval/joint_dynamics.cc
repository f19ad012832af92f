#include "core/eval/joint_dynamics.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"

namespace smd {
namespace {

// Joint positions [frames, 3 * joints] linearly interpolated to kFeatureFps.
FeatureRows Resample(const FeatureRows& joints, double fps, int count) {
  const int frames = static_cast<int>(joints.rows());
  const int out_frames = static_cast<int>(std::floor((frames - 1) * kFeatureFps / fps + 1e-9)) + 1;
  FeatureRows out(out_frames, 3 * count);
  for (int i = 0; i < out_frames; ++i) {
    const double t = i * fps / kFeatureFps;
    const int a = std::min(static_cast<int>(std::floor(t)), frames - 1);
    const int b = std::min(a + 1, frames - 1);
    const float w = static_cast<float>(t - a);
    out.row(i) = (1 - w) * joints.row(a).head(3 * count) + w * joints.row(b).head(3 * count);
  }
  return out;
}

// Per-frame differences of [F, 3J] positions (or their differences) over dt.
FeatureRows Differences(const FeatureRows& x, double dt) {
  if (x.rows() < 2) return FeatureRows(0, x.cols());
  return (x.bottomRows(x.rows() - 1) - x.topRows(x.rows() - 1)) / static_cast<float>(dt);
}

// The norm of every joint's 3-vector in every frame, appended to `out`.
void AppendNorms(const FeatureRows& v, std::vector<float>* out) {
  for (int f = 0; f < v.rows(); ++f) {
    for (int j = 0; j < v.cols() / 3; ++j) out->push_back(v.row(f).segment<3>(3 * j).norm());
  }
}

Percentiles Of(std::vector<float> values) {
  Percentiles p;
  if (values.empty()) return p;
  auto at = [&](double q) {
    const size_t i = std::min(values.size() - 1, static_cast<size_t>(q * (values.size() - 1) + 0.5));
    std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(i), values.end());
    return static_cast<double>(values[i]);
  };
  p.p50 = at(0.50);
  p.p95 = at(0.95);
  p.p99 = at(0.99);
  p.max = *std::max_element(values.begin(), values.end());
  return p;
}

}  // namespace

absl::Status JointDynamics::Add(const FeatureRows& joints, double fps, int joints_counted) {
  if (!(fps > 0) || !std::isfinite(fps)) return absl::InvalidArgumentError(absl::StrCat("fps: ", fps));
  if (joints_counted < 1 || joints.cols() % 3 != 0 || joints.cols() < 3 * joints_counted) {
    return absl::InvalidArgumentError(absl::StrCat("joints: ", joints.cols(), " columns, need 3 per joint and ",
                                                   joints_counted, " joints at least"));
  }
  if (joints.rows() == 0) return absl::OkStatus();
  if (!joints.allFinite()) return absl::InvalidArgumentError("joints: non-finite value");
  const double dt = 1 / kFeatureFps;
  const FeatureRows velocity = Differences(Resample(joints, fps, joints_counted), dt);
  const FeatureRows acceleration = Differences(velocity, dt);
  AppendNorms(velocity, &speed_);
  AppendNorms(acceleration, &acceleration_);
  AppendNorms(Differences(acceleration, dt), &jerk_);
  return absl::OkStatus();
}

JointDynamicsSummary JointDynamics::Summary() const {
  JointDynamicsSummary s;
  s.speed = Of(speed_);
  s.acceleration = Of(acceleration_);
  s.jerk = Of(jerk_);
  s.samples = static_cast<long>(speed_.size());
  return s;
}

}  // namespace smd
