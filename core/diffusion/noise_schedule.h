// The forward (noising) process of a diffusion model: the cosine schedule of paper Eq. 6
// and q(x_t | x_0) of Eq. 5.
//
//   SMD_ASSIGN_OR_RETURN(NoiseSchedule schedule, NoiseSchedule::Cosine(1000));
//   at::Tensor x_t = schedule.QSample(x0, t, torch::randn_like(x0));  // t in [1, T]
//
// Timesteps are 1-based as in the paper: t = 1 is the least noisy step, t = T the most,
// and alpha_bar(0) = 1 stands for the clean sample. (The paper's sentence that alpha_bar
// approaches 1 near T is reversed; here alpha_bar(T) ~ 0, see METHOD-NOTES.md.)
#ifndef SMD_CORE_DIFFUSION_NOISE_SCHEDULE_H_
#define SMD_CORE_DIFFUSION_NOISE_SCHEDULE_H_

#include <vector>

#include <ATen/core/Tensor.h>

#include "absl/status/statusor.h"

namespace smd {

class NoiseSchedule {
 public:
  // f(t) = cos^2(((t / T + s) / (1 + s)) * pi / 2) with s = 0.008, alpha_bar_t = f(t) / f(0),
  // beta_t = min(1 - alpha_bar_t / alpha_bar_{t-1}, kMaxBeta) and alpha_bar recomputed as
  // the product of (1 - beta) so the two stay consistent.
  //
  // `shift` divides the signal-to-noise ratio alpha_bar / (1 - alpha_bar) of every t by
  // shift^2 (log-SNR shifted by -2 log shift; Hoogeboom et al. 2023, "simple diffusion"):
  // alpha_bar'_t = alpha_bar_t / (alpha_bar_t + shift^2 (1 - alpha_bar_t)). Why: a motion
  // window is ~10^5 strongly correlated numbers, so under the plain schedule its content is
  // still legible at high t and what kind of motion it becomes is settled in the top few
  // steps; shift > 1 spreads that decision over more of the path. shift = 1 is the plain
  // cosine schedule (every model before the option). INVALID_ARGUMENT unless num_steps >= 1
  // and shift is in [kMinShift, kMaxShift] (beyond them the least or the most noisy steps
  // stop being steps of a schedule: shift 64 already noises t = 1 to alpha_bar 0.86).
  static absl::StatusOr<NoiseSchedule> Cosine(int num_steps, double shift = 1.0);
  static constexpr double kMaxBeta = 0.999;
  static constexpr double kMinShift = 1.0 / 64;
  static constexpr double kMaxShift = 64;

  int num_steps() const { return static_cast<int>(alpha_bar_.size()) - 1; }
  // t in [0, T]; alpha_bar(0) = 1.
  double alpha_bar(int t) const { return alpha_bar_[t]; }
  // t in [1, T].
  double beta(int t) const { return 1.0 - alpha_bar_[t] / alpha_bar_[t - 1]; }

  // sqrt(alpha_bar_t) x0 + sqrt(1 - alpha_bar_t) noise, with t an int64 tensor [B] of
  // timesteps in [1, T] and x0, noise [B, ...] on one device.
  at::Tensor QSample(const at::Tensor& x0, const at::Tensor& t, const at::Tensor& noise) const;

 private:
  explicit NoiseSchedule(std::vector<double> alpha_bar) : alpha_bar_(std::move(alpha_bar)) {}
  std::vector<double> alpha_bar_;  // [T + 1]
};

}  // namespace smd

#endif  // SMD_CORE_DIFFUSION_NOISE_SCHEDULE_H_
