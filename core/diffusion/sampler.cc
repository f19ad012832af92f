#include "core/diffusion/sampler.h"

#include <cmath>

#include <torch/torch.h>

#include "absl/strings/str_cat.h"
#include "core/util/status_macros.h"

namespace smd {

absl::StatusOr<SamplerKind> ParseSamplerKind(absl::string_view name) {
  if (name == "ddpm") return SamplerKind::kDdpm;
  if (name == "ddim") return SamplerKind::kDdim;
  return absl::InvalidArgumentError(
      absl::StrCat("sampler: expected \"ddpm\" or \"ddim\", got \"", name, "\""));
}

const char* SamplerKindName(SamplerKind kind) {
  return kind == SamplerKind::kDdpm ? "ddpm" : "ddim";
}

absl::StatusOr<SamplingPlan> SamplingPlan::Create(const NoiseSchedule& schedule,
                                                  SamplerSpec spec) {
  const int T = schedule.num_steps();
  if (spec.steps < 1 || spec.steps > T) {
    return absl::InvalidArgumentError(
        absl::StrCat("sampler steps must be in [1, ", T, "], got ", spec.steps));
  }
  SamplingPlan plan;
  plan.kind_ = spec.kind;
  const int K = spec.steps;
  // tau_j = round(j * T / K) for j = K .. 1: distinct because T / K >= 1.
  for (int j = K; j >= 1; --j) {
    plan.t_.push_back(static_cast<int>(std::llround(static_cast<double>(j) * T / K)));
  }
  for (int i = 0; i < K; ++i) {
    plan.ab_.push_back(schedule.alpha_bar(plan.t_[i]));
    plan.ab_prev_.push_back(i + 1 < K ? schedule.alpha_bar(plan.t_[i + 1]) : 1.0);
  }
  return plan;
}

at::Tensor SamplingPlan::PosteriorMean(int i, const at::Tensor& x_t, const at::Tensor& x0) const {
  const double ab = ab_[i], ab_prev = ab_prev_[i];
  const double alpha = ab / ab_prev, beta = 1.0 - alpha;
  const double c0 = std::sqrt(ab_prev) * beta / (1.0 - ab);
  const double ct = std::sqrt(alpha) * (1.0 - ab_prev) / (1.0 - ab);
  return c0 * x0 + ct * x_t;
}

double SamplingPlan::PosteriorVariance(int i) const {
  const double ab = ab_[i], ab_prev = ab_prev_[i];
  return (1.0 - ab / ab_prev) * (1.0 - ab_prev) / (1.0 - ab);
}

at::Tensor SamplingPlan::Step(int i, const at::Tensor& x_t, const at::Tensor& x0_hat,
                              const at::Tensor& noise) const {
  if (kind_ == SamplerKind::kDdim) {
    // eta = 0: x_prev = sqrt(ab_prev) x0 + sqrt(1 - ab_prev) eps, eps implied by x_t.
    const double ab = ab_[i], ab_prev = ab_prev_[i];
    const at::Tensor eps = (x_t - std::sqrt(ab) * x0_hat) / std::sqrt(1.0 - ab);
    return std::sqrt(ab_prev) * x0_hat + std::sqrt(1.0 - ab_prev) * eps;
  }
  at::Tensor mean = PosteriorMean(i, x_t, x0_hat);
  if (!NeedsNoise(i)) return mean;
  return mean + std::sqrt(PosteriorVariance(i)) * noise;
}

absl::StatusOr<at::Tensor> SampleLoop(
    const SamplingPlan& plan, at::Tensor x_start,
    const std::function<absl::StatusOr<at::Tensor>(const at::Tensor&, int)>& denoise,
    const std::function<at::Tensor()>& make_noise) {
  at::Tensor x = std::move(x_start);
  for (int i = 0; i < plan.num_steps(); ++i) {
    SMD_ASSIGN_OR_RETURN(at::Tensor x0_hat, denoise(x, plan.timestep(i)));
    x = plan.Step(i, x, x0_hat, plan.NeedsNoise(i) ? make_noise() : at::Tensor());
  }
  return x;
}

}  // namespace smd
