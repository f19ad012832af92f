// Reverse-process samplers over a NoiseSchedule: ancestral DDPM (Algorithm 1, with the
// posterior of Eq. 10-11), DDPM respaced to K <= T steps, and deterministic DDIM (eta = 0)
// with K <= T steps. All predict x0 with the model, as the paper's STAE does.
//
// A SamplingPlan is one request's list of steps. It is a stepper rather than a loop so the
// server can advance many requests, each at its own step of its own plan, in one batched
// forward (issue "smd-server"); SampleLoop below is the loop for one caller.
//
//   SMD_ASSIGN_OR_RETURN(SamplingPlan plan, SamplingPlan::Create(schedule, {kDdim, 50}));
//   for (int i = 0; i < plan.num_steps(); ++i) {
//     at::Tensor x0_hat = model(x, plan.timestep(i));
//     x = plan.Step(i, x, x0_hat, plan.NeedsNoise(i) ? noise : at::Tensor());
//   }
#ifndef SMD_CORE_DIFFUSION_SAMPLER_H_
#define SMD_CORE_DIFFUSION_SAMPLER_H_

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <ATen/core/Tensor.h>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/diffusion/noise_schedule.h"

namespace smd {

enum class SamplerKind { kDdpm, kDdim };

// "ddpm" or "ddim"; INVALID_ARGUMENT naming the value otherwise.
absl::StatusOr<SamplerKind> ParseSamplerKind(absl::string_view name);
const char* SamplerKindName(SamplerKind kind);

struct SamplerSpec {
  SamplerKind kind = SamplerKind::kDdim;
  int steps = 50;  // K; DDPM with K = T is the paper's full ancestral sampler
};

class SamplingPlan {
 public:
  // Timesteps tau_1 < ... < tau_K spread evenly over [1, T] with tau_K = T.
  // INVALID_ARGUMENT unless 1 <= spec.steps <= T.
  static absl::StatusOr<SamplingPlan> Create(const NoiseSchedule& schedule, SamplerSpec spec);

  SamplerKind kind() const { return kind_; }
  int num_steps() const { return static_cast<int>(t_.size()); }
  // The model timestep of step i; step 0 is the noisiest (t = T).
  int timestep(int i) const { return t_[i]; }
  // DDPM adds fresh noise on every step but the last; DDIM never does.
  bool NeedsNoise(int i) const { return kind_ == SamplerKind::kDdpm && i + 1 < num_steps(); }

  // x at the next (less noisy) step from x at step i and the model's x0 prediction.
  // `noise` ~ N(0, I) shaped like x_t when NeedsNoise(i), ignored otherwise.
  at::Tensor Step(int i, const at::Tensor& x_t, const at::Tensor& x0_hat,
                  const at::Tensor& noise) const;

  // The posterior q(x_prev | x_t, x0) of step i over the plan's (respaced) chain: mean
  // (Eq. 11 with the respaced beta) and variance beta~ = beta (1 - ab_prev) / (1 - ab_t).
  at::Tensor PosteriorMean(int i, const at::Tensor& x_t, const at::Tensor& x0) const;
  double PosteriorVariance(int i) const;

 private:
  SamplerKind kind_ = SamplerKind::kDdim;
  std::vector<int> t_;          // step i -> model timestep, descending
  std::vector<double> ab_;      // alpha_bar at t_[i]
  std::vector<double> ab_prev_; // alpha_bar at t_[i + 1] (1 after the last step)
};

// Runs a whole plan from x_T = `x_start` (already ~ N(0, I)). `denoise(x_t, t)` returns
// the x0 prediction for model timestep t; `make_noise()` returns fresh N(0, I) shaped like
// x. The first error from `denoise` is returned.
absl::StatusOr<at::Tensor> SampleLoop(
    const SamplingPlan& plan, at::Tensor x_start,
    const std::function<absl::StatusOr<at::Tensor>(const at::Tensor&, int)>& denoise,
    const std::function<at::Tensor()>& make_noise);

}  // namespace smd

#endif  // SMD_CORE_DIFFUSION_SAMPLER_H_
