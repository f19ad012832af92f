// What the scheduler asks of a model at each denoising step, behind an interface so that
// scheduler tests can inject a predictor whose failures they choose (a row that fails,
// a batch that fails), and the server passes the real bundle.
//
//   BundleDenoiser denoiser(&bundle);
//   Scheduler scheduler(&denoiser, {.max_rows = 48});
//
// Implementations never throw: every failure is a Status.
#ifndef SMD_SERVER_DENOISER_H_
#define SMD_SERVER_DENOISER_H_

#include <cstdint>
#include <vector>

#include <torch/torch.h>

#include "absl/status/statusor.h"
#include "core/diffusion/noise_schedule.h"
#include "core/model/model_bundle.h"
#include "core/model/motion_generator.h"

namespace smd::server {

class Denoiser {
 public:
  virtual ~Denoiser() = default;

  // The guided x0 prediction [F_i, rows_per_frame(), 3] of every item, from one batched
  // forward (GuidedPredictions). Called from the scheduler's thread only.
  virtual absl::StatusOr<std::vector<torch::Tensor>> Predict(const std::vector<DenoiseItem>& items) = 0;
  // The motion rows [F, rows_per_frame(), 3] on the CPU of the normalised rows `x_n` that
  // sampling ends with (or of an x0 estimate, for previews).
  virtual absl::StatusOr<torch::Tensor> Decode(const torch::Tensor& x_n) = 0;

  virtual int64_t rows_per_frame() const = 0;  // k + 2
  virtual const NoiseSchedule& schedule() const = 0;  // the one the model was trained with
  virtual torch::Device device() const = 0;    // where x_t lives
};

// The model bundle as a Denoiser. `bundle` must outlive it.
class BundleDenoiser final : public Denoiser {
 public:
  explicit BundleDenoiser(ModelBundle* bundle)
      : bundle_(bundle), schedule_(*NoiseSchedule::Cosine(bundle->diffusion_steps, bundle->noise_shift)) {}

  absl::StatusOr<std::vector<torch::Tensor>> Predict(const std::vector<DenoiseItem>& items) override;
  absl::StatusOr<torch::Tensor> Decode(const torch::Tensor& x_n) override;
  int64_t rows_per_frame() const override { return bundle_->config.k + 2; }
  const NoiseSchedule& schedule() const override { return schedule_; }
  torch::Device device() const override { return bundle_->basis.device(); }

 private:
  ModelBundle* bundle_;
  NoiseSchedule schedule_;
};

}  // namespace smd::server

#endif  // SMD_SERVER_DENOISER_H_
