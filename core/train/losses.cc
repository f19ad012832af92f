#include "core/train/losses.h"

#include <string>

#include "core/body/body_forward.h"

namespace smd {
namespace {

// Mean over valid frames of `per_frame` [B, F] (already reduced over the frame's elements).
torch::Tensor MaskedFrameMean(const torch::Tensor& per_frame, const torch::Tensor& mask) {
  torch::Tensor m = mask.to(per_frame.dtype());
  return (per_frame * m).sum() / m.sum().clamp_min(1.0);
}

// Frame-to-frame steps x_i - x_i-1 along the frame axis (1): [B, F - 1, ...].
torch::Tensor FrameSteps(const torch::Tensor& x) { return x.slice(1, 1) - x.slice(1, 0, -1); }

// World positions [B, F, n, 3] of the sole vertices: R (U_feet C) + P.
torch::Tensor SoleWorldPositions(const torch::Tensor& rows, const torch::Tensor& foot_basis, int k) {
  torch::Tensor canonical = torch::matmul(foot_basis, rows.slice(2, 0, k));  // [B, F, n, 3]
  absl::StatusOr<torch::Tensor> r = AxisAngleToMatrix(rows.select(2, k));   // [B, F, 3, 3]
  TORCH_CHECK(r.ok(), std::string(r.status().message()));
  return torch::matmul(canonical, r->transpose(-1, -2)) + rows.select(2, k + 1).unsqueeze(2);
}

}  // namespace

torch::Tensor FootBasis(const torch::Tensor& basis, const std::vector<int>& feet) {
  torch::Tensor index = torch::tensor(std::vector<int64_t>(feet.begin(), feet.end()), torch::kInt64);
  return basis.index_select(0, index.to(basis.device()));
}

torch::Tensor CoefficientWeights(const Normalizer& normalizer) {
  torch::Tensor var = normalizer.std().slice(0, 0, normalizer.k()).square();
  return var / var.mean();
}

torch::Tensor CanonicalMeshLoss(const torch::Tensor& pred, const torch::Tensor& target,
                                const torch::Tensor& mask, int num_vertices) {
  torch::Tensor per_frame = (pred - target).square().sum({2, 3}) / (3.0 * num_vertices);
  return MaskedFrameMean(per_frame, mask);
}

LossTerms ComputeLosses(const torch::Tensor& pred_n, const torch::Tensor& target_n,
                        const torch::Tensor& mask, const Normalizer& normalizer,
                        const torch::Tensor& coefficient_weights, int num_vertices,
                        const LossWeights& weights, const torch::Tensor& foot_basis) {
  const int k = normalizer.k();
  LossTerms l;
  torch::Tensor err_n = pred_n - target_n;
  torch::Tensor row_weights = torch::ones({k + 2}, err_n.options());
  row_weights.slice(0, k).fill_(weights.root_rows);
  l.diffusion = MaskedFrameMean(
      (err_n.square().mean(3) * row_weights).sum(2) / row_weights.sum(), mask);
  l.coefficient = MaskedFrameMean(
      (err_n.slice(2, 0, k).square() * coefficient_weights).mean({2, 3}), mask);

  torch::Tensor target_rows = normalizer.Denormalize(target_n);
  torch::Tensor data_heading = HeadingAngle(target_rows.select(2, k)).detach();
  torch::Tensor target = FromRootVelocityAlong(target_rows, data_heading);
  torch::Tensor pred = FromRootVelocityAlong(normalizer.Denormalize(pred_n), data_heading);
  l.mesh = CanonicalMeshLoss(pred.slice(2, 0, k), target.slice(2, 0, k), mask, num_vertices);
  torch::Tensor root_err = pred.slice(2, k) - target.slice(2, k);  // [B, F, 2, 3]
  l.position = MaskedFrameMean(root_err.square().mean({2, 3}), mask);

  torch::Tensor p = pred.select(2, k + 1), q = target.select(2, k + 1);  // [B, F, 3]
  torch::Tensor dp = FrameSteps(p) - FrameSteps(q);
  torch::Tensor pair_mask = mask.slice(1, 1).logical_and(mask.slice(1, 0, -1));
  l.residual = MaskedFrameMean(dp.square().mean(2), pair_mask);

  l.foot = torch::zeros({}, err_n.options());
  l.ground = torch::zeros({}, err_n.options());
  if (foot_basis.defined() && foot_basis.size(0) > 0) {
    torch::Tensor w = SoleWorldPositions(pred, foot_basis, k), v = SoleWorldPositions(target, foot_basis, k);
    torch::Tensor dw = FrameSteps(w) - FrameSteps(v);
    l.foot = MaskedFrameMean(dw.square().mean({2, 3}), pair_mask);
    torch::Tensor lowest = w.select(3, 1).amin(2) - v.select(3, 1).amin(2);  // [B, F]
    l.ground = MaskedFrameMean(lowest.square(), mask);
  }

  l.total = weights.diffusion * l.diffusion + weights.coefficient * l.coefficient +
            weights.mesh * l.mesh + weights.position * l.position +
            weights.residual * l.residual + weights.foot * l.foot + weights.ground * l.ground;
  return l;
}

}  // namespace smd
