// Properties of the bundled default model, models/smd-default.smdmodel: the model users
// get, checked on bodies it never saw.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <torch/torch.h>

#include "core/body/body_forward.h"
#include "core/body/poses.h"
#include "core/body/procedural_body.h"
#include "core/eval/physical_metrics.h"
#include "core/eval/reference_motion.h"
#include "core/eval/shape_consistency.h"
#include "core/model/model_bundle.h"
#include "core/model/motion_generator.h"
#include "core/motion/clip_grounding.h"
#include "core/motion/foot_locking.h"

namespace smd {
namespace {

struct Bundled {
  ModelBundle bundle;
  BodyModel body;
  std::unique_ptr<BodyModelTensors> tensors;
};

Bundled* Shared() {
  static Bundled* b = [] () -> Bundled* {
    const std::string path = std::string(SMD_SOURCE_DIR) + "/models/smd-default.smdmodel";
    absl::StatusOr<ModelBundle> bundle = LoadModelBundle(path, torch::kCPU);
    EXPECT_TRUE(bundle.ok()) << bundle.status();
    if (!bundle.ok()) return nullptr;
    auto* out = new Bundled{*std::move(bundle), *BuildProceduralBody(), nullptr};
    out->tensors = std::make_unique<BodyModelTensors>(
        *BodyModelTensors::Create(out->body, c10::Device(c10::kCPU)));
    return out;
  }();
  return b;
}

// A new body in `pose`, standing upright and facing +Z (the root rotation zeroed): the
// generator takes a target's facing as is (core/model/motion_generator.h).
Vertices NewBody(const Bundled& b, uint32_t shape_seed, BodyPose pose) {
  pose.rotations.row(0).setZero();
  return *PoseVertices(*b.tensors, RandomShape(b.body, shape_seed), pose);
}

// "a person walks forward" on a new body, 80 frames (4 s). Several seeds: one seed can
// happen to walk while most shuffle (the model of 13 Dec 2026 did, on seed 3 of 3-5).
constexpr uint64_t kWalkSeeds[] = {1, 2, 3};

MeshMotion Walk(Bundled& b, uint64_t seed) {
  MotionGenerator gen(&b.bundle);
  const Vertices target = NewBody(b, 4242, TPose(b.body.num_joints()));
  torch::Tensor z_s = *gen.ShapeEmbedding(target);
  torch::Tensor z_d = *gen.TextEmbedding("a person walks forward");
  GenerateOptions o;
  o.frames = 80;
  o.seed = seed;
  return ToMeshMotion(b.bundle, *gen.Generate(z_d, z_s, o));
}

TEST(BundledModel, LoadsAndMatchesTheProceduralBody) {
  Bundled* b = Shared();
  ASSERT_NE(b, nullptr);
  EXPECT_TRUE(CheckBundleTopology(b->bundle, b->body.TemplateMesh()).ok());
  EXPECT_EQ(b->bundle.action_names.size(), 10u);
  EXPECT_FALSE(b->bundle.body.left_foot.empty());
  EXPECT_LE(std::filesystem::file_size(std::string(SMD_SOURCE_DIR) + "/models/smd-default.smdmodel"),
            30u * 1000 * 1000);
}

// The shape encoder sees identity through pose: two poses of one new body embed closer
// together than two new bodies in the same pose.
TEST(BundledModel, ShapeEncoderSeparatesBodiesNotPoses) {
  Bundled* b = Shared();
  ASSERT_NE(b, nullptr);
  MotionGenerator gen(&b->bundle);
  double same_sum = 0, other_sum = 0;
  int closer = 0, trials = 0;
  for (uint32_t s = 0; s < 5; ++s) {
    // Natural poses (the shape encoder learnt from the procedural motions' poses); uniformly
    // random joint angles are far outside them.
    const BodyPose pose_a = TPose(b->body.num_joints()), pose_b = APose();
    torch::Tensor a1 = *gen.ShapeEmbedding(NewBody(*b, 5000 + s, pose_a));
    torch::Tensor a2 = *gen.ShapeEmbedding(NewBody(*b, 5000 + s, pose_b));
    torch::Tensor other = *gen.ShapeEmbedding(NewBody(*b, 6000 + s, pose_a));
    const double same = (a1 - a2).norm().item<double>(), diff = (a1 - other).norm().item<double>();
    closer += same < diff;
    same_sum += same;
    other_sum += diff;
    ++trials;
  }
  // On average by a clear margin, and in most single comparisons (a random second body can
  // happen to be close to the first).
  EXPECT_LT(same_sum, other_sum) << same_sum / trials << " vs " << other_sum / trials;
  EXPECT_GE(closer, trials - 1);
}

// Through real motion too (the procedural library's own clips on new bodies, the floor of
// `smd eval shape`): every frame maps close to its own body's T-pose, and much closer than
// to another new body's.
TEST(BundledModel, ShapeEncoderKeepsIdentityThroughRealMotion) {
  Bundled* b = Shared();
  ASSERT_NE(b, nullptr);
  ShapeConsistencyMeter own(&b->bundle.shape, b->bundle.basis), other(&b->bundle.shape, b->bundle.basis);
  const std::vector<std::string> actions = {"walk", "sit_down_stand_up", "crawl", "jumping_jacks"};
  auto centred = [&](const Vertices& v) {
    torch::Tensor t = torch::from_blob(const_cast<float*>(v.data()), {v.rows(), 3}, torch::kFloat32).clone();
    return t - b->bundle.body.joint_regressor[0].to(torch::kCPU).matmul(t);
  };
  for (uint32_t s = 0; s < actions.size(); ++s) {
    const uint32_t seed = 7100 + s;
    absl::StatusOr<ReferenceMotion> c = ProceduralReferenceMotion(
        b->body, *b->tensors, b->bundle.basis, actions[s], RandomShape(b->body, seed), 40, 11 + s);
    ASSERT_TRUE(c.ok()) << c.status();
    own.Add(c->coefficients, centred(NewBody(*b, seed, TPose(b->body.num_joints()))));
    other.Add(c->coefficients, centred(NewBody(*b, seed + 100, TPose(b->body.num_joints()))));
  }
  const ShapeConsistency mine = own.Result(), theirs = other.Result();
  std::printf("real motion: within %.1f mm, own T-pose %.1f mm, another body's %.1f mm\n",
              mine.within_mm.mean, mine.target_mm.mean, theirs.target_mm.mean);
  EXPECT_LT(mine.within_mm.mean, 5);
  EXPECT_LT(mine.target_mm.mean, 10);
  EXPECT_LT(2 * mine.target_mm.mean, theirs.target_mm.mean);
}

// "a person walks forward" on a new body: the body stays upright and above the ground.
TEST(BundledModel, WalkPromptKeepsTheBodyUprightAndAboveGround) {
  Bundled* b = Shared();
  ASSERT_NE(b, nullptr);
  for (uint64_t seed : kWalkSeeds) {
    MeshMotion m = Walk(*b, seed);
    PhysicalMetrics pm = *ComputePhysicalMetrics(m.vertices, m.num_vertices(),
                                                 {b->bundle.body.left_foot, b->bundle.body.right_foot});
    EXPECT_LT(pm.penetration_mm, 20) << "feet sink, seed " << seed;
    // Upright: the head (SMPL joint 15) stays well above the pelvis (joint 0).
    for (int f = 0; f < m.num_frames(); f += 10) {
      EXPECT_GT(m.joints(f, 3 * 15 + 1) - m.joints(f, 1), 0.3f) << "frame " << f << ", seed " << seed;
    }
  }
}

// "a person walks forward" travels at walking pace (the data's walks: 1-1.5 m/s; at
// least 0.5 m/s here) with the feet on the ground, on every seed. Measured on the model's
// own output, after the contact grounding smd generate adds, and with planted feet held
// still as smd generate finally writes it. The model of 13 Dec 2026 travelled 0.03 m on
// seed 2. Root-only foot locking (until 15 Dec 2026) took half the travel away; bending
// the legs keeps the root's travel, and the feet must then travel with it.
TEST(BundledModel, WalkPromptTravelsWithFeetOnTheGround) {
  Bundled* b = Shared();
  ASSERT_NE(b, nullptr);
  const std::vector<std::vector<int>> feet = {b->bundle.body.left_foot, b->bundle.body.right_foot};
  auto travel = [](const MeshMotion& m) {
    const Eigen::Vector3f start = m.root_translation.row(0).transpose();
    const Eigen::Vector3f end = m.root_translation.row(m.num_frames() - 1).transpose();
    return std::hypot(end.x() - start.x(), end.z() - start.z());
  };
  for (uint64_t seed : kWalkSeeds) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    MeshMotion m = Walk(*b, seed);  // 80 frames = 4 s
    const float travelled = travel(m);
    PhysicalMetrics raw = *ComputePhysicalMetrics(m.vertices, m.num_vertices(), feet);
    ASSERT_TRUE(GroundMeshMotion({}, &m).ok());
    PhysicalMetrics grounded = *ComputePhysicalMetrics(m.vertices, m.num_vertices(), feet);
    absl::StatusOr<LegRig> legs = b->bundle.body.Legs();
    ASSERT_TRUE(legs.ok()) << legs.status();
    ASSERT_TRUE(LockPlantedFeet({}, *legs, &m).ok());
    ProjectOntoBasis(b->bundle, &m);  // as FinishedMeshMotion does
    PhysicalMetrics locked = *ComputePhysicalMetrics(m.vertices, m.num_vertices(), feet);
    // Each foot's sole centre, first frame to last: a walk that only slides its feet
    // along with the root has them held back now.
    float feet_travel = 1e9f;
    for (const std::vector<int>& foot : feet) {
      Eigen::Vector2f first = Eigen::Vector2f::Zero(), last = Eigen::Vector2f::Zero();
      for (int v : foot) {
        first += Eigen::Vector2f(m.vertices(0, 3 * v), m.vertices(0, 3 * v + 2));
        last += Eigen::Vector2f(m.vertices(m.num_frames() - 1, 3 * v), m.vertices(m.num_frames() - 1, 3 * v + 2));
      }
      feet_travel = std::min(feet_travel, (last - first).norm() / foot.size());
    }
    std::printf("walk seed %d: travelled %.2f m, the feet %.2f m in 4 s; floating %.1f mm raw, "
                "%.1f mm grounded; skating %.1f mm grounded, %.1f mm locked\n",
                static_cast<int>(seed), travelled, feet_travel, raw.floating_mm,
                grounded.floating_mm, grounded.skating_mm, locked.skating_mm);
    EXPECT_GT(travelled, 2.0f);
    EXPECT_LT(travelled, 8.0f);
    EXPECT_LT(raw.floating_mm + raw.penetration_mm, 60.0);
    EXPECT_LT(grounded.floating_mm, 20.0);
    EXPECT_LT(grounded.max_penetration_mm, 1e-3);
    // Holding planted feet still keeps the walk walking.
    EXPECT_LE(locked.skating_mm, 0.5 * grounded.skating_mm);
    EXPECT_GT(feet_travel, 0.6f * travelled);  // measured 0.75-0.92: the ends fall mid-stride
    EXPECT_EQ(travel(m), travelled);  // the root is left alone
    EXPECT_NEAR(locked.floating_mm, grounded.floating_mm, 0.5);  // feet moved along the floor
  }
}

}  // namespace
}  // namespace smd
