#include "core/diffusion/noise_schedule.h"

#include <cmath>

#include <torch/torch.h>

#include "absl/strings/str_cat.h"

namespace smd {

absl::StatusOr<NoiseSchedule> NoiseSchedule::Cosine(int num_steps, double shift) {
  if (num_steps < 1) {
    return absl::InvalidArgumentError(
        absl::StrCat("diffusion steps must be at least 1, got ", num_steps));
  }
  if (!(shift >= kMinShift && shift <= kMaxShift)) {
    return absl::InvalidArgumentError(
        absl::StrCat("noise shift must be in [", kMinShift, ", ", kMaxShift, "], got ", shift));
  }
  constexpr double s = 0.008;
  auto f = [&](int t) {
    const double c = std::cos((static_cast<double>(t) / num_steps + s) / (1 + s) * M_PI / 2);
    return c * c;
  };
  // The unclipped alpha_bar_t, shifted; shift 1 is left untouched so that models trained
  // before the option sample exactly as they did.
  const double shift2 = shift * shift;
  auto target = [&](int t) {
    const double ab = f(t) / f(0);
    return shift == 1.0 ? ab : ab / (ab + shift2 * (1.0 - ab));
  };
  std::vector<double> alpha_bar(num_steps + 1);
  alpha_bar[0] = 1.0;
  double previous = 1.0;  // target(t - 1), unclipped
  for (int t = 1; t <= num_steps; ++t) {
    const double current = target(t);
    const double beta = std::min(1.0 - current / previous, kMaxBeta);
    alpha_bar[t] = alpha_bar[t - 1] * (1.0 - beta);
    previous = current;
  }
  return NoiseSchedule(std::move(alpha_bar));
}

at::Tensor NoiseSchedule::QSample(const at::Tensor& x0, const at::Tensor& t,
                                  const at::Tensor& noise) const {
  const torch::Tensor table =
      torch::tensor(alpha_bar_, torch::kFloat64).to(x0.device(), torch::kFloat32);
  std::vector<int64_t> shape(x0.dim(), 1);
  shape[0] = x0.size(0);
  const torch::Tensor ab = table.index_select(0, t.to(x0.device())).view(shape);
  return ab.sqrt() * x0 + (1 - ab).sqrt() * noise;
}

}  // namespace smd
