// SolveLeg (core/motion/leg_ik.h): the ankle reaches a reachable target, the bones keep
// their lengths, the knee keeps its side, and an unreachable target stretches the leg
// towards it.
#include "core/motion/leg_ik.h"

#include <gtest/gtest.h>

namespace smd {
namespace {

// A standing leg: hip at 0.9 m, knee slightly forward (+Z), ankle at 0.1 m.
LegJoints Standing() {
  return {Eigen::Vector3f(0.1f, 0.9f, 0), Eigen::Vector3f(0.1f, 0.5f, 0.03f), Eigen::Vector3f(0.1f, 0.1f, 0)};
}

TEST(SolveLeg, ReachesTheTargetKeepingBoneLengthsAndTheKneeSide) {
  const LegJoints leg = Standing();
  const float thigh = (leg.knee - leg.hip).norm(), shin = (leg.ankle - leg.knee).norm();
  for (const Eigen::Vector3f& move : {Eigen::Vector3f(0, 0.1f, -0.2f), Eigen::Vector3f(0, 0.1f, 0.25f),
                                      Eigen::Vector3f(0.05f, 0.1f, 0.1f)}) {
    const Eigen::Vector3f target = leg.ankle + move;
    const LegSolution s = SolveLeg(leg, target, Eigen::Vector3f::UnitZ());
    EXPECT_TRUE(s.reached);
    EXPECT_LT((s.ankle - target).norm(), 1e-5f);
    EXPECT_NEAR((s.knee - leg.hip).norm(), thigh, 1e-5f);
    EXPECT_NEAR((s.ankle - s.knee).norm(), shin, 1e-5f);
    // The knee stays in front of the hip-ankle line, as it was.
    const Eigen::Vector3f u = (s.ankle - leg.hip).normalized();
    const Eigen::Vector3f off = (s.knee - leg.hip) - (s.knee - leg.hip).dot(u) * u;
    EXPECT_GT(off.z(), 0);
    // The rotations carry the old bones onto the new ones.
    EXPECT_LT((leg.hip + s.thigh * (leg.knee - leg.hip) - s.knee).norm(), 1e-5f);
    EXPECT_LT((s.knee + s.shin * (leg.ankle - leg.knee) - s.ankle).norm(), 1e-5f);
  }
}

TEST(SolveLeg, LeavesTheLegAloneForItsOwnAnkle) {
  const LegJoints leg = Standing();
  const LegSolution s = SolveLeg(leg, leg.ankle, Eigen::Vector3f::UnitZ());
  EXPECT_LT((s.knee - leg.knee).norm(), 1e-5f);
  EXPECT_LT((s.ankle - leg.ankle).norm(), 1e-5f);
}

TEST(SolveLeg, StretchesTowardsAnUnreachableTarget) {
  const LegJoints leg = Standing();
  const float reach = (leg.knee - leg.hip).norm() + (leg.ankle - leg.knee).norm();
  const Eigen::Vector3f target = leg.hip + Eigen::Vector3f(0, -2, 1);
  const LegSolution s = SolveLeg(leg, target, Eigen::Vector3f::UnitZ());
  EXPECT_FALSE(s.reached);
  EXPECT_NEAR((s.ankle - leg.hip).norm(), 0.999f * reach, 1e-4f);
  EXPECT_LT(((s.ankle - leg.hip).normalized() - (target - leg.hip).normalized()).norm(), 1e-5f);
}

TEST(SolveLeg, BendsAStraightLegForward) {
  LegJoints leg = Standing();
  leg.knee = Eigen::Vector3f(0.1f, 0.5f, 0);  // straight
  const LegSolution s = SolveLeg(leg, leg.ankle + Eigen::Vector3f(0, 0.2f, 0), Eigen::Vector3f::UnitZ());
  EXPECT_TRUE(s.reached);
  EXPECT_GT(s.knee.z(), 0.05f);
}

}  // namespace
}  // namespace smd
