#include "core/eval/joint_dynamics.h"

#include <cmath>

#include <gtest/gtest.h>

namespace smd {
namespace {

// 22 joints moving along x by x(t): every joint's speed is |x'(t)|.
FeatureRows Motion(int frames, double fps, double (*x)(double)) {
  FeatureRows joints = FeatureRows::Zero(frames, 3 * kFeatureJoints);
  for (int f = 0; f < frames; ++f) {
    for (int j = 0; j < kFeatureJoints; ++j) joints(f, 3 * j) = static_cast<float>(x(f / fps));
  }
  return joints;
}

TEST(JointDynamics, ConstantVelocityHasNoAccelerationAtAnyFrameRate) {
  for (double fps : {20.0, 30.0, 120.0}) {
    JointDynamics d;
    ASSERT_TRUE(d.Add(Motion(static_cast<int>(3 * fps), fps, [](double t) { return 1.5 * t; }), fps).ok());
    const JointDynamicsSummary s = d.Summary();
    EXPECT_NEAR(s.speed.p50, 1.5, 1e-3) << fps;
    EXPECT_NEAR(s.speed.max, 1.5, 1e-3) << fps;
    EXPECT_LT(s.acceleration.max, 1e-2) << fps;
    EXPECT_LT(s.jerk.max, 1.0) << fps;
    EXPECT_EQ(s.samples, (59) * kFeatureJoints) << fps;  // 60 frames at 20 fps, 59 differences
  }
}

// x = A sin(w t): speed peaks at A w, acceleration at A w^2, jerk at A w^3 (finite
// differences at 20 fps come within a few per cent for w = 2 pi).
TEST(JointDynamics, SineMotionPeaksAtItsDerivatives) {
  JointDynamics d;
  ASSERT_TRUE(d.Add(Motion(200, 20, [](double t) { return 0.1 * std::sin(2 * M_PI * t); }), 20).ok());
  const JointDynamicsSummary s = d.Summary();
  const double w = 2 * M_PI;
  EXPECT_NEAR(s.speed.max, 0.1 * w, 0.03 * 0.1 * w);
  EXPECT_NEAR(s.acceleration.max, 0.1 * w * w, 0.05 * 0.1 * w * w);
  EXPECT_NEAR(s.jerk.max, 0.1 * w * w * w, 0.08 * 0.1 * w * w * w);
  EXPECT_LT(s.speed.p50, s.speed.p95);
}

// One frame's jump is a spike in the acceleration's tail, not in its median.
TEST(JointDynamics, AJitteredFrameShowsInTheTail) {
  FeatureRows joints = Motion(100, 20, [](double t) { return t; });
  joints(50, 0) += 0.05f;  // 5 cm on one joint in one frame
  JointDynamics d;
  ASSERT_TRUE(d.Add(joints, 20).ok());
  const JointDynamicsSummary s = d.Summary();
  EXPECT_LT(s.acceleration.p50, 1e-2);
  EXPECT_NEAR(s.acceleration.max, 2 * 0.05 * 400, 1.0);  // x'' peaks at 2 h / dt^2
}

TEST(JointDynamics, RejectsBadInput) {
  JointDynamics d;
  EXPECT_FALSE(d.Add(Motion(10, 20, [](double t) { return t; }), 0).ok());
  EXPECT_FALSE(d.Add(FeatureRows::Zero(10, 3 * 5), 20).ok());  // fewer than 22 joints
  FeatureRows bad = Motion(10, 20, [](double t) { return t; });
  bad(3, 4) = std::nanf("");
  EXPECT_FALSE(d.Add(bad, 20).ok());
  EXPECT_EQ(d.Summary().samples, 0);
}

}  // namespace
}  // namespace smd
