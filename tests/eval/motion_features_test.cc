#include "core/eval/motion_features.h"

#include <cmath>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "core/body/body_forward.h"
#include "core/eval/clip_features.h"
#include "core/motion/procedural_motion.h"
#include "tests/testing/procedural_bodies.h"

namespace smd {
namespace {

struct Fixture {
  BodyModel body;
  std::unique_ptr<BodyModelTensors> tensors;
  FeatureSkeleton skeleton;
};

// The procedural body; its mean shape's rest joints are the reference skeleton.
const Fixture& Shared() {
  static const Fixture* f = [] {
    auto* out = new Fixture{testing::SharedProceduralBody(2000), nullptr, {}};
    out->tensors = std::make_unique<BodyModelTensors>(
        *BodyModelTensors::Create(out->body, c10::Device(c10::kCPU)));
    out->skeleton = *BodyFeatureSkeleton(out->body);
    return out;
  }();
  return *f;
}

// The joints [F, 3J] regressed from the meshes of a procedural clip on a body of `shape`
// (core/eval/clip_features.h).
FeatureRows ClipJoints(const std::string& action, const Eigen::VectorXf& shape, uint32_t seed,
                       int frames) {
  const Fixture& f = Shared();
  ProceduralClipSpec spec = SampleProceduralSpec(*ParseAction(action),
                                                 std::vector<float>(shape.data(), shape.data() + shape.size()), seed);
  spec.num_frames = frames;
  absl::StatusOr<MotionClip> clip = GenerateProceduralClip(f.body, spec);
  EXPECT_TRUE(clip.ok()) << clip.status();
  absl::StatusOr<FeatureRows> joints = ClipJointPositions(f.body, *f.tensors, *clip);
  EXPECT_TRUE(joints.ok()) << joints.status();
  return *joints;
}

FeatureRows Features(const FeatureRows& joints, double fps = 20) {
  absl::StatusOr<FeatureRows> features =
      MotionFeatures(joints, fps, Shared().body.parents, Shared().skeleton, "test motion");
  EXPECT_TRUE(features.ok()) << features.status();
  return features.ok() ? *features : FeatureRows();
}

// Every joint moved by the same rigid transform (or scale) about the origin.
FeatureRows Transformed(const FeatureRows& joints, const Eigen::Matrix3f& m, const Eigen::Vector3f& t) {
  FeatureRows out = joints;
  for (int f = 0; f < joints.rows(); ++f) {
    for (int j = 0; j < joints.cols() / 3; ++j) {
      out.block<1, 3>(f, 3 * j) = (m * joints.block<1, 3>(f, 3 * j).transpose() + t).transpose();
    }
  }
  return out;
}

TEST(MotionFeatures, Are263PerFrameAt20FpsWithBinaryContacts) {
  const FeatureRows joints = ClipJoints("walk", Eigen::VectorXf(), 1, 40);
  const FeatureRows f = Features(joints);
  ASSERT_EQ(f.rows(), 39);
  ASSERT_EQ(f.cols(), 263);
  EXPECT_TRUE(f.allFinite());
  for (int t = 0; t < f.rows(); ++t) {
    for (int c = 259; c < 263; ++c) EXPECT_TRUE(f(t, c) == 0 || f(t, c) == 1);
  }
  // 6-D rotations are two orthonormal columns.
  for (int j = 0; j < 21; ++j) {
    const Eigen::Vector3f a = f.block<1, 3>(5, 67 + 6 * j).transpose(), b = f.block<1, 3>(5, 70 + 6 * j).transpose();
    EXPECT_NEAR(a.norm(), 1, 1e-4);
    EXPECT_NEAR(b.norm(), 1, 1e-4);
    EXPECT_NEAR(a.dot(b), 0, 1e-4);
  }
  EXPECT_EQ(Features(joints), f) << "same joints, same features";
}

TEST(MotionFeatures, IgnoreWhereTheMotionIsAndWhichWayItFaces) {
  const FeatureRows joints = ClipJoints("walk", Eigen::VectorXf(), 2, 40);
  const FeatureRows moved = Transformed(
      joints, Eigen::AngleAxisf(1.1f, Eigen::Vector3f::UnitY()).toRotationMatrix(), {3.0f, 0.4f, -2.0f});
  EXPECT_LT((Features(moved) - Features(joints)).cwiseAbs().maxCoeff(), 2e-4f);
}

TEST(MotionFeatures, IgnoreTheSizeOfTheBody) {
  // A body 25 % larger in every direction making the same movement: the same features.
  const FeatureRows joints = ClipJoints("run", Eigen::VectorXf(), 3, 40);
  const FeatureRows larger = Transformed(joints, 1.25f * Eigen::Matrix3f::Identity(), Eigen::Vector3f::Zero());
  EXPECT_LT((Features(larger) - Features(joints)).cwiseAbs().maxCoeff(), 2e-4f);

  // Two bodies of the body model's shape space doing the same clip differ far less than two
  // actions on the same body do.
  const Fixture& fx = Shared();
  const FeatureRows a = Features(ClipJoints("walk", RandomShape(fx.body, 11), 4, 40));
  const FeatureRows b = Features(ClipJoints("walk", RandomShape(fx.body, 12), 4, 40));
  const FeatureRows run = Features(ClipJoints("run", RandomShape(fx.body, 11), 4, 40));
  const float across_bodies = (a - b).cwiseAbs().mean();
  const float across_actions = (a - run).cwiseAbs().mean();
  EXPECT_LT(across_bodies, 0.2f * across_actions) << across_bodies << " vs " << across_actions;
}

TEST(MotionFeatures, AreResampledTo20Fps) {
  // The same joints at 40 fps (midpoints between frames) give the 20 fps features.
  const FeatureRows joints = ClipJoints("jump", Eigen::VectorXf(), 5, 30);
  FeatureRows fine(2 * joints.rows() - 1, joints.cols());
  for (int t = 0; t < fine.rows(); ++t) {
    fine.row(t) = t % 2 == 0 ? joints.row(t / 2) : FeatureRows(0.5f * (joints.row(t / 2) + joints.row(t / 2 + 1)));
  }
  EXPECT_LT((Features(fine, 40) - Features(joints)).cwiseAbs().maxCoeff(), 1e-4f);
}

TEST(MotionFeatures, StandingStillHasNoVelocityFeetInContactAndTheRootAboveTheFloor) {
  const FeatureRows one = ClipJoints("walk", Eigen::VectorXf(), 6, 2);
  FeatureRows still(10, one.cols());
  for (int t = 0; t < still.rows(); ++t) still.row(t) = one.row(0);
  const FeatureRows f = Features(still);
  EXPECT_LT(f.leftCols(3).cwiseAbs().maxCoeff(), 1e-6f);
  EXPECT_LT(f.block(0, 193, f.rows(), 66).cwiseAbs().maxCoeff(), 1e-6f);
  EXPECT_EQ(f.rightCols(4).minCoeff(), 1.0f);
  // The reference body's pelvis stands at about its rest height above the floor.
  const FeatureSkeleton& s = Shared().skeleton;
  const float rest_height = s.rest(0, 1) - std::min(s.rest(7, 1), s.rest(10, 1));
  EXPECT_NEAR(f(0, 3), rest_height, 0.15f * rest_height);
}

TEST(MotionFeatures, AWalkGoesForwardWithFeetInTurn) {
  const FeatureRows f = Features(ClipJoints("walk", Eigen::VectorXf(), 7, 80));
  EXPECT_GT(f.col(2).mean(), 0.01f) << "metres per frame forward, in the heading frame";
  EXPECT_LT(std::abs(f.col(1).mean()), 0.5f * f.col(2).mean()) << "not sideways";
  const float left = f.col(259).mean(), right = f.col(261).mean();
  EXPECT_GT(left, 0.1f);
  EXPECT_LT(left, 0.95f);
  EXPECT_GT(right, 0.1f);
  EXPECT_LT(right, 0.95f);
}

TEST(ClipFeatures, AreTheFeaturesOfTheRegressedJointsOfClipsAndMeshMotions) {
  const Fixture& fx = Shared();
  ProceduralClipSpec spec = SampleProceduralSpec(Action::kWalk, {}, 9);
  spec.num_frames = 30;
  const MotionClip clip = *GenerateProceduralClip(fx.body, spec);
  absl::StatusOr<FeatureRows> features = ClipFeatures(fx.body, *fx.tensors, clip, fx.skeleton);
  ASSERT_TRUE(features.ok()) << features.status();
  const FeatureRows joints = *ClipJointPositions(fx.body, *fx.tensors, clip);
  EXPECT_EQ(*features, Features(joints));
  MeshMotion generated;
  generated.fps = 20;
  generated.joints = joints;
  generated.parents = fx.body.parents;
  EXPECT_EQ(*MeshMotionFeatures(generated, fx.skeleton, "generated walk"), *features);
  generated.fps = 0;
  absl::Status bad = MeshMotionFeatures(generated, fx.skeleton, "generated walk").status();
  EXPECT_NE(bad.message().find("generated walk"), std::string::npos) << bad;
}

TEST(MotionFeatures, RefuseWhatTheyAreNotDefinedOnNamingTheSource) {
  const Fixture& fx = Shared();
  const FeatureRows joints = ClipJoints("walk", Eigen::VectorXf(), 8, 10);
  auto code = [&](const FeatureRows& j, double fps, std::vector<int> parents) {
    absl::Status s = MotionFeatures(j, fps, parents, fx.skeleton, "clip.npz").status();
    EXPECT_NE(s.message().find("clip.npz"), std::string::npos) << s;
    return s.code();
  };
  const auto kInvalid = absl::StatusCode::kInvalidArgument;
  EXPECT_EQ(code(joints, 0, fx.body.parents), kInvalid);
  EXPECT_EQ(code(joints, std::nan(""), fx.body.parents), kInvalid);
  std::vector<int> other = fx.body.parents;
  other[4] = 2;
  EXPECT_EQ(code(joints, 20, other), kInvalid);
  EXPECT_EQ(code(joints.topRows(1), 20, fx.body.parents), kInvalid);
  EXPECT_EQ(code(joints.topRows(2), 60, fx.body.parents), kInvalid) << "2 frames at 60 fps: not 2 at 20";
  EXPECT_EQ(code(joints.leftCols(30), 20, fx.body.parents), kInvalid);
  FeatureRows nan = joints;
  nan(3, 5) = std::nanf("");
  EXPECT_EQ(code(nan, 20, fx.body.parents), kInvalid);
  EXPECT_EQ(code(FeatureRows::Zero(10, joints.cols()), 20, fx.body.parents), kInvalid) << "no legs";
}

}  // namespace
}  // namespace smd
