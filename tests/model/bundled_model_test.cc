// Properties of the bundled default model, models/smd-default.smdmodel: the model users
// get, checked on bodies it never saw.
#include <filesystem>

#include <gtest/gtest.h>
#include <torch/torch.h>

#include "core/body/body_forward.h"
#include "core/body/poses.h"
#include "core/body/procedural_body.h"
#include "core/eval/physical_metrics.h"
#include "core/model/model_bundle.h"
#include "core/model/motion_generator.h"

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

Vertices NewBody(const Bundled& b, uint32_t shape_seed, const BodyPose& pose) {
  return *PoseVertices(*b.tensors, RandomShape(b.body, shape_seed), pose);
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
  int closer = 0, trials = 0;
  for (uint32_t s = 0; s < 5; ++s) {
    const BodyPose pose_a = RandomPose(900 + s), pose_b = RandomPose(950 + s);
    torch::Tensor a1 = *gen.ShapeEmbedding(NewBody(*b, 5000 + s, pose_a));
    torch::Tensor a2 = *gen.ShapeEmbedding(NewBody(*b, 5000 + s, pose_b));
    torch::Tensor other = *gen.ShapeEmbedding(NewBody(*b, 6000 + s, pose_a));
    const double same = (a1 - a2).norm().item<double>(), diff = (a1 - other).norm().item<double>();
    closer += same < diff;
    ++trials;
  }
  EXPECT_EQ(closer, trials);
}

// "a person walks forward" on a new body: the root travels, the body stays upright and its
// feet stay near the ground.
TEST(BundledModel, WalkPromptWalksWithFeetOnTheGround) {
  Bundled* b = Shared();
  ASSERT_NE(b, nullptr);
  MotionGenerator gen(&b->bundle);
  const Vertices target = NewBody(*b, 4242, TPose(b->body.num_joints()));
  torch::Tensor z_s = *gen.ShapeEmbedding(target);
  torch::Tensor z_d = *gen.TextEmbedding("a person walks forward");
  GenerateOptions o;
  o.frames = 80;
  o.seed = 3;
  torch::Tensor x0 = *gen.Generate(z_d, z_s, o);
  MeshMotion m = ToMeshMotion(b->bundle, x0);
  const Eigen::Vector3f start = m.root_translation.row(0).transpose();
  const Eigen::Vector3f end = m.root_translation.row(m.num_frames() - 1).transpose();
  const float travelled = std::hypot(end.x() - start.x(), end.z() - start.z());
  EXPECT_GT(travelled, 1.0f) << "4 s of walking should cover well over a metre";
  PhysicalMetrics pm = *ComputePhysicalMetrics(m.vertices, m.num_vertices(),
                                               {b->bundle.body.left_foot, b->bundle.body.right_foot});
  EXPECT_LT(pm.floating_mm, 50) << "feet float";
  EXPECT_LT(pm.penetration_mm, 50) << "feet sink";
  // Upright: the head (SMPL joint 15) stays well above the pelvis (joint 0).
  for (int f = 0; f < m.num_frames(); f += 10) {
    EXPECT_GT(m.joints(f, 3 * 15 + 1) - m.joints(f, 1), 0.3f) << "frame " << f;
  }
}

}  // namespace
}  // namespace smd
