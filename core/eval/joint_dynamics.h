// How fast, and how abruptly, a motion's joints move: the speed, acceleration and jerk of
// every joint in every frame, by finite differences, gathered over many motions into
// percentiles. Real performers bound these (a hand rarely passes 10 m/s); a generator that
// jitters between frames shows it here first, in the acceleration and jerk tails.
//
//   JointDynamics dynamics;
//   dynamics.Add(motion.joints, motion.fps);          // [F, 3J] metres, any fps
//   JointDynamicsSummary s = dynamics.Summary();       // s.acceleration.p99 in m/s^2
//
// Joints are resampled to kFeatureFps first (core/eval/motion_features.h), so motions at
// different frame rates are differenced over the same time step: at 120 fps, capture
// noise alone would dominate the jerk.
#ifndef SMD_CORE_EVAL_JOINT_DYNAMICS_H_
#define SMD_CORE_EVAL_JOINT_DYNAMICS_H_

#include <vector>

#include "absl/status/status.h"
#include "core/eval/motion_features.h"

namespace smd {

struct Percentiles {
  double p50 = 0, p95 = 0, p99 = 0, max = 0;
};

struct JointDynamicsSummary {
  Percentiles speed;         // m/s
  Percentiles acceleration;  // m/s^2
  Percentiles jerk;          // m/s^3
  long samples = 0;          // (joint, frame) speed samples
};

class JointDynamics {
 public:
  // joints [F, 3J] world metres at `fps`. Only the first `joints` joints count (SMPL's
  // first 22 by default: the hands' own joints are not in every skeleton). INVALID_ARGUMENT
  // for a non-positive fps, a width that is not 3 * J with J >= joints, or non-finite values.
  // A motion too short for a difference adds nothing to that difference.
  absl::Status Add(const FeatureRows& joints, double fps, int joints_counted = kFeatureJoints);
  JointDynamicsSummary Summary() const;

 private:
  std::vector<float> speed_, acceleration_, jerk_;
};

}  // namespace smd

#endif  // SMD_CORE_EVAL_JOINT_DYNAMICS_H_
