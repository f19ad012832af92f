#include "core/model/normalizer.h"

#include "absl/strings/str_cat.h"

namespace smd {

absl::StatusOr<Normalizer> Normalizer::FromStats(const NormalizationStats& stats, int k) {
  if (k < 1 || k > stats.k) {
    return absl::InvalidArgumentError(
        absl::StrCat("model k = ", k, " must be in [1, ", stats.k, "] (the dataset's k)"));
  }
  auto pick = [&](const Eigen::VectorXf& v) {
    torch::Tensor all =
        torch::from_blob(const_cast<float*>(v.data()), {stats.k + 2, 3}, torch::kFloat32).clone();
    return torch::cat({all.slice(0, 0, k), all.slice(0, stats.k, stats.k + 2)}, 0);
  };
  return FromTensors(pick(stats.mean), pick(stats.std));
}

absl::StatusOr<Normalizer> Normalizer::FromTensors(torch::Tensor mean, torch::Tensor std) {
  if (mean.dim() != 2 || mean.size(1) != 3 || mean.size(0) < 3 || !mean.sizes().equals(std.sizes())) {
    return absl::InvalidArgumentError("normaliser: mean and std must both be [k + 2, 3]");
  }
  if (!(std.min().item<float>() > 0)) {
    return absl::InvalidArgumentError("normaliser: std must be positive");
  }
  Normalizer n;
  n.mean_ = mean.to(torch::kFloat32).contiguous();
  n.std_ = std.to(torch::kFloat32).contiguous();
  return n;
}

torch::Tensor Normalizer::Normalize(const torch::Tensor& x) const { return (x - mean_) / std_; }

torch::Tensor Normalizer::Denormalize(const torch::Tensor& x_n) const {
  return x_n * std_ + mean_;
}

Normalizer Normalizer::To(const torch::Device& device) const {
  Normalizer n;
  n.mean_ = mean_.to(device);
  n.std_ = std_.to(device);
  return n;
}

Normalizer Normalizer::WithRow(int row, const torch::Tensor& mean, const torch::Tensor& std) const {
  Normalizer n;
  n.mean_ = mean_.clone();
  n.std_ = std_.clone();
  n.mean_[row].copy_(mean);
  n.std_[row].copy_(std);
  return n;
}

}  // namespace smd
