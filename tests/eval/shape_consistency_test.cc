#include "core/eval/shape_consistency.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

namespace smd {
namespace {

ShapeModel IdentityFreeShapeModel(int k, int latent) {
  ShapeModel m;
  m.config.k = k;
  m.config.latent = latent;
  m.config.codec = {4, 4, 4, 4, 3};
  m.net = ShapeAutoencoder(m.config);
  m.net->eval();
  m.mean = torch::zeros({k, 3});
  m.std = torch::ones({k, 3});
  return m;
}

TEST(ShapeConsistency, ConstantSequenceHasNoDriftAndExactBasisHasNoCompressionError) {
  torch::manual_seed(0);
  const int N = 30, k = 6;
  ShapeModel shape = IdentityFreeShapeModel(k, 8);
  // An orthonormal basis of 6 columns, and a target inside its span.
  torch::Tensor basis = std::get<0>(torch::linalg::qr(torch::randn({N, k})));
  torch::Tensor c = torch::randn({k, 3});
  torch::Tensor target = basis.matmul(c);
  ShapeConsistencyMeter meter(&shape, basis);
  meter.Add(c.unsqueeze(0).repeat({5, 1, 1}), target);
  ShapeConsistency r = meter.Result();
  EXPECT_EQ(r.sequences, 1);
  EXPECT_NEAR(r.within_mm.mean, 0, 1e-3);
  EXPECT_NEAR(r.compression_mm.mean, 0, 1e-3);
  // The frames are the target itself, so they map to the target's T-pose exactly.
  EXPECT_NEAR(r.target_mm.mean, 0, 1e-3);
}

TEST(ShapeConsistency, DriftingSequenceAndOutOfSpanTargetAreMeasured) {
  torch::manual_seed(1);
  const int N = 30, k = 6;
  ShapeModel shape = IdentityFreeShapeModel(k, 8);
  torch::Tensor basis = std::get<0>(torch::linalg::qr(torch::randn({N, k})));
  torch::Tensor frames = torch::randn({5, k, 3});
  torch::Tensor target = torch::randn({N, 3});  // not in the span: compression error > 0
  ShapeConsistencyMeter meter(&shape, basis);
  meter.Add(frames, target);
  ShapeConsistency r = meter.Result();
  EXPECT_GT(r.within_mm.mean, 0);
  EXPECT_GT(r.compression_mm.mean, 100);  // unit-scale residuals are hundreds of mm
}

}  // namespace
}  // namespace smd
