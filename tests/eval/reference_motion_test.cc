#include "core/eval/reference_motion.h"

#include <cmath>

#include <gtest/gtest.h>
#include <torch/torch.h>

#include "core/body/procedural_body.h"
#include "core/eval/ground_speed.h"
#include "core/spectral/spectral_basis.h"
#include "core/spectral/tensor_transform.h"

namespace smd {
namespace {

struct Fixture {
  BodyModel body;
  std::unique_ptr<BodyModelTensors> tensors;
  torch::Tensor basis;  // [N, 16]
};

const Fixture& Shared() {
  static const Fixture* f = [] {
    auto* out = new Fixture{*BuildProceduralBody(), nullptr, {}};
    out->tensors = std::make_unique<BodyModelTensors>(
        *BodyModelTensors::Create(out->body, c10::Device(c10::kCPU)));
    SpectralBasis basis = *ComputeSpectralBasis(out->body.TemplateMesh(), {.k = 16});
    out->basis = *BasisTensor(basis, torch::kCPU);
    return out;
  }();
  return *f;
}

TEST(ProceduralReferenceMotion, IsTheClipInCanonicalCoefficientsAndRepeatable) {
  const Fixture& f = Shared();
  const Eigen::VectorXf shape = RandomShape(f.body, 3);
  absl::StatusOr<ReferenceMotion> real =
      ProceduralReferenceMotion(f.body, *f.tensors, f.basis, "walk", shape, 30, 7);
  ASSERT_TRUE(real.ok()) << real.status();
  const torch::Tensor* walk = &real->coefficients;
  ASSERT_EQ(walk->sizes(), (std::vector<int64_t>{30, 16, 3}));
  // The root is removed: the first coefficient is sqrt(N) times the mean vertex (the
  // constant eigenvector), which stays near the pelvis while the walk travels metres.
  const float n = static_cast<float>(f.basis.size(0));
  EXPECT_LT((*walk).select(1, 0).abs().max().item<float>() / std::sqrt(n), 0.3f);
  EXPECT_GT((*walk).std(0).abs().sum().item<float>(), 0) << "the pose changes over frames";
  // The walk's own trajectory comes with it: 30 frames at 20 fps of a walk travel.
  ASSERT_EQ(real->root_translation.rows(), 30);
  EXPECT_EQ(real->fps, 20);
  EXPECT_GT(GroundSpeed(real->root_translation, real->fps), 0.3);
  absl::StatusOr<ReferenceMotion> again =
      ProceduralReferenceMotion(f.body, *f.tensors, f.basis, "walk", shape, 30, 7);
  ASSERT_TRUE(again.ok());
  EXPECT_TRUE(torch::equal(*walk, again->coefficients));
  absl::StatusOr<ReferenceMotion> other =
      ProceduralReferenceMotion(f.body, *f.tensors, f.basis, "walk", shape, 30, 8);
  ASSERT_TRUE(other.ok());
  EXPECT_FALSE(torch::equal(*walk, other->coefficients));
}

TEST(ProceduralReferenceMotion, RefusesUnknownActionsAndOtherBases) {
  const Fixture& f = Shared();
  const Eigen::VectorXf shape = RandomShape(f.body, 3);
  absl::StatusOr<ReferenceMotion> dance =
      ProceduralReferenceMotion(f.body, *f.tensors, f.basis, "dance", shape, 30, 7);
  EXPECT_EQ(dance.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(dance.status().message().find("dance"), std::string::npos) << dance.status();
  absl::StatusOr<ReferenceMotion> small = ProceduralReferenceMotion(
      f.body, *f.tensors, torch::zeros({100, 16}), "walk", shape, 30, 7);
  EXPECT_EQ(small.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(small.status().message().find("N = 100"), std::string::npos) << small.status();
}

}  // namespace
}  // namespace smd
