// Normalisation of x0 for the denoiser: x_n = (x - mean) / std per (row, axis), with the
// training split's statistics (core/data/dataset_format.h NormalizationStats).
//
// Unlike the authors' code, the root rotation and translation rows are normalised too:
// the procedural runs travel up to ~20 m in a window, and left unnormalised those rows
// would sit far outside the N(0, I) the diffusion assumes (METHOD-NOTES "Motion layout").
// The translation row is normalised in the denoiser's velocity form
// (core/model/root_trajectory.h), with statistics the trainer computes from the training
// split (WithRow); the dataset's own statistics are of positions.
// A model can use fewer coefficients than the dataset holds (k <= dataset k): the first
// k coefficient rows and the two root rows are kept.
#ifndef SMD_CORE_MODEL_NORMALIZER_H_
#define SMD_CORE_MODEL_NORMALIZER_H_

#include <torch/torch.h>

#include "absl/status/statusor.h"
#include "core/data/dataset_format.h"

namespace smd {

class Normalizer {
 public:
  // INVALID_ARGUMENT if k < 1 or k > stats.k.
  static absl::StatusOr<Normalizer> FromStats(const NormalizationStats& stats, int k);
  // mean, std: [k + 2, 3] float32. INVALID_ARGUMENT on other shapes or std <= 0.
  static absl::StatusOr<Normalizer> FromTensors(torch::Tensor mean, torch::Tensor std);

  int k() const { return static_cast<int>(mean_.size(0)) - 2; }
  const torch::Tensor& mean() const { return mean_; }  // [k + 2, 3]
  const torch::Tensor& std() const { return std_; }

  // x: [..., k + 2, 3] on any device.
  torch::Tensor Normalize(const torch::Tensor& x) const;
  torch::Tensor Denormalize(const torch::Tensor& x_n) const;
  Normalizer To(const torch::Device& device) const;
  // A copy with row `row`'s statistics replaced: mean, std [3], std > 0.
  Normalizer WithRow(int row, const torch::Tensor& mean, const torch::Tensor& std) const;

 private:
  torch::Tensor mean_, std_;
};

}  // namespace smd

#endif  // SMD_CORE_MODEL_NORMALIZER_H_
