#include "core/eval/shape_consistency.h"

#include <cmath>

namespace smd {

void ShapeConsistencyMeter::Sums::Add(const torch::Tensor& distances) {
  torch::Tensor d = distances.to(torch::kFloat64).flatten();
  sum += d.sum().item<double>();
  sum_sq += d.square().sum().item<double>();
  count += d.numel();
}

MeanStd ShapeConsistencyMeter::Sums::MillimetreStats() const {
  if (count == 0) return {};
  const double mean = sum / count;
  return {1000.0 * mean, 1000.0 * std::sqrt(std::max(0.0, sum_sq / count - mean * mean))};
}

ShapeConsistencyMeter::ShapeConsistencyMeter(ShapeModel* shape, torch::Tensor basis)
    : shape_(shape), basis_(std::move(basis)) {}

torch::Tensor ShapeConsistencyMeter::TPose(const torch::Tensor& coefficients) {
  torch::Tensor z = shape_->Embed(coefficients);
  torch::Tensor decoded = shape_->Decode(z);  // [B, k, 3]
  return basis_.matmul(decoded);
}

void ShapeConsistencyMeter::Add(const torch::Tensor& coefficients,
                                const torch::Tensor& target_vertices) {
  torch::NoGradGuard no_grad;
  const torch::Device device = basis_.device();
  torch::Tensor c = coefficients.to(device);
  torch::Tensor v = target_vertices.to(device);
  torch::Tensor frames = TPose(c);                                     // [F, N, 3]
  within_.Add((frames - frames.mean(0, true)).norm(2, -1));
  torch::Tensor target_coefficients = basis_.t().matmul(v);             // [k, 3]
  torch::Tensor target = TPose(target_coefficients.unsqueeze(0));       // [1, N, 3]
  target_.Add((frames - target).norm(2, -1));
  compression_.Add((v - basis_.matmul(target_coefficients)).norm(2, -1));
  ++sequences_;
}

ShapeConsistency ShapeConsistencyMeter::Result() const {
  ShapeConsistency r;
  r.within_mm = within_.MillimetreStats();
  r.target_mm = target_.MillimetreStats();
  r.compression_mm = compression_.MillimetreStats();
  r.sequences = sequences_;
  return r;
}

}  // namespace smd
