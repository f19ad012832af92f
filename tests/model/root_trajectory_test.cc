#include "core/model/root_trajectory.h"

#include <cmath>

#include <gtest/gtest.h>
#include <torch/torch.h>

#include "core/body/body_forward.h"

namespace smd {
namespace {

constexpr int kK = 4;

// A walk of F frames at `speed` m/frame towards heading `yaw`, slowly turning, with the
// pelvis bobbing: rows [F, k + 2, 3] re-centred so frame 0 is at x = z = 0.
torch::Tensor Walk(int F, float yaw, float speed, float turn_per_frame) {
  torch::Tensor rows = torch::randn({F, kK + 2, 3});
  float x = 0, z = 0;
  for (int f = 0; f < F; ++f) {
    const float heading = yaw + turn_per_frame * f;
    if (f > 0) {
      x += speed * std::sin(heading);
      z += speed * std::cos(heading);
    }
    rows[f][kK] = torch::tensor({0.0f, heading, 0.0f});  // a pure yaw
    rows[f][kK + 1] = torch::tensor({x, 0.9f + 0.02f * std::sin(0.5f * f), z});
  }
  return rows;
}

TEST(RootTrajectory, RoundTripRestoresPositions) {
  torch::manual_seed(3);
  torch::Tensor rows = Walk(30, 0.7f, 0.06f, 0.03f);
  // A tilt on top of the yaw: the heading must still come out right.
  rows.select(1, kK).select(1, 0).add_(0.2f);
  torch::Tensor back = FromRootVelocity(ToRootVelocity(rows));
  EXPECT_LT((back - rows).abs().max().item<float>(), 1e-5f);
}

TEST(RootTrajectory, VelocityIsTheSameWhicheverWayTheWalkFaces) {
  torch::manual_seed(4);
  torch::Tensor a = ToRootVelocity(Walk(20, 0.0f, 0.07f, 0.0f));
  torch::Tensor b = ToRootVelocity(Walk(20, 2.5f, 0.07f, 0.0f));
  torch::Tensor va = a.select(1, kK + 1), vb = b.select(1, kK + 1);
  EXPECT_LT((va - vb).abs().max().item<float>(), 1e-5f);
  // Forward speed in +Z of the heading frame, nothing sideways; frame 0 is still.
  EXPECT_NEAR(va[5][2].item<float>(), 0.07f, 1e-5f);
  EXPECT_NEAR(va[5][0].item<float>(), 0.0f, 1e-5f);
  EXPECT_NEAR(va[0][2].item<float>(), 0.0f, 1e-6f);
}

TEST(RootTrajectory, PaddingAfterTheValidFramesChangesNothingBefore) {
  torch::manual_seed(5);
  torch::Tensor rows = torch::zeros({2, 12, kK + 2, 3});
  rows[0] = Walk(12, 1.0f, 0.05f, 0.02f);
  rows[1].slice(0, 0, 8).copy_(Walk(8, -1.0f, 0.05f, 0.0f));  // 4 padded frames of zeros
  torch::Tensor v = ToRootVelocity(rows);
  v[1].slice(0, 8).normal_();  // whatever a model predicts for padding
  torch::Tensor back = FromRootVelocity(v);
  EXPECT_LT((back[1].slice(0, 0, 8) - rows[1].slice(0, 0, 8)).abs().max().item<float>(), 1e-5f);
  EXPECT_LT((back[0] - rows[0]).abs().max().item<float>(), 1e-5f);
}

TEST(RootTrajectory, HeadingOfAPureYaw) {
  torch::Tensor yaw = torch::tensor({{0.0f, 0.3f, 0.0f}, {0.0f, -2.0f, 0.0f}});
  torch::Tensor h = HeadingAngle(yaw);
  EXPECT_NEAR(h[0].item<float>(), 0.3f, 1e-5f);
  EXPECT_NEAR(h[1].item<float>(), -2.0f, 1e-5f);
}

// Turned to face +Z at its start, a walk keeps its mesh, its velocity form, its turns and
// its tilt; only where it goes in the world changes.
TEST(RootTrajectory, FaceForwardTurnsTheStartToPlusZAndKeepsTheVelocityForm) {
  torch::manual_seed(6);
  torch::Tensor rows = Walk(25, 2.5f, 0.07f, 0.02f);
  rows.select(1, kK).select(1, 0).add_(0.15f);  // a forward lean on top of the yaw
  torch::Tensor turned = FaceForward(rows);
  EXPECT_NEAR(HeadingAngle(turned[0][kK]).item<float>(), 0.0f, 1e-5f);
  // Later frames keep their heading relative to the first (the walk's turn).
  torch::Tensor before = HeadingAngle(rows.select(1, kK)), after = HeadingAngle(turned.select(1, kK));
  EXPECT_NEAR((after[20] - after[0]).item<float>(), (before[20] - before[0]).item<float>(), 1e-4f);
  EXPECT_TRUE(torch::equal(turned.slice(1, 0, kK), rows.slice(1, 0, kK)));
  EXPECT_LT((ToRootVelocity(turned) - ToRootVelocity(rows)).select(1, kK + 1).abs().max().item<float>(), 1e-5f);
  // The lean survives: the angle between the body's up axis and +Y is unchanged.
  auto tilt = [](const torch::Tensor& aa) {
    return AxisAngleToMatrix(aa)->select(-1, 1).select(-1, 1).acos();  // R e_y . e_y
  };
  EXPECT_LT((tilt(turned.select(1, kK)) - tilt(rows.select(1, kK))).abs().max().item<float>(), 1e-4f);
  // It now walks off along +Z (it started facing 2.5 rad away), the height untouched.
  EXPECT_GT(turned[3][kK + 1][2].item<float>(), 0.15f);
  EXPECT_NEAR(turned[3][kK + 1][0].item<float>(), 0.0f, 0.02f);
  EXPECT_TRUE(torch::equal(turned.select(1, kK + 1).select(1, 1), rows.select(1, kK + 1).select(1, 1)));
}

}  // namespace
}  // namespace smd
