// `smd train`: trains the STAE denoiser and its condition encoders on a dataset, with the
// shape model frozen, and writes the serving bundle (core/model/model_bundle.h).
//
//   SMD_ASSIGN_OR_RETURN(TrainReport r, TrainDenoiser(config, body, basis, torch::kCPU));
//
// The run directory (config.out) holds:
//   config.json       the resolved config
//   checkpoint.smdckpt  weights, EMA weights, optimiser state and step, every
//                     checkpoint_every steps (atomic); a run with a checkpoint resumes
//                     from it exactly (same batches, noise and dropout as an
//                     uninterrupted run: every step draws from generators seeded by
//                     (seed, step))
//   metrics.jsonl     one JSON object per log_every steps (loss terms, lr, it/s) and per
//                     validation (EMA model on the val split, fixed batches)
//   model.smdmodel    the bundle with the EMA weights, written at the end
//
// Each step: a batch of windows cropped to random lengths, t ~ U{1..T}, x_t = q(x_t | x0),
// conditions dropped independently (drop_dynamic, drop_shape) for guidance, the dynamic
// condition a caption (text_fraction of the samples) or the action label, the shape
// condition the frozen shape encoder's embedding of the subject in its T-pose or one of
// its posed meshes; the losses of core/train/losses.h; AdamW with warm-up and cosine decay;
// global gradient clipping; EMA.
#ifndef SMD_CORE_TRAIN_TRAINER_H_
#define SMD_CORE_TRAIN_TRAINER_H_

#include <cstdint>
#include <string>

#include <c10/core/Device.h>

#include "absl/status/statusor.h"
#include "core/body/body_model.h"
#include "core/spectral/spectral_basis.h"
#include "core/train/train_config.h"

namespace smd {

struct TrainReport {
  int64_t steps = 0;         // total steps done (including resumed ones)
  int64_t resumed_from = 0;  // 0 for a fresh run
  double final_loss = 0;     // mean training loss over the last log interval
  double validation_loss = 0;
  std::string bundle;        // path of model.smdmodel
};

inline constexpr char kCheckpointFileName[] = "checkpoint.smdckpt";
inline constexpr char kMetricsFileName[] = "metrics.jsonl";
inline constexpr char kBundleFileName[] = "model.smdmodel";

// `body` and `basis` are the dataset's (checked against its manifest); the basis may have
// more coefficients than the model uses. `stop_after` > 0 stops (with a checkpoint) after
// that many steps of this call, for tests of resume.
absl::StatusOr<TrainReport> TrainDenoiser(const TrainConfig& config, const BodyModel& body,
                                          const SpectralBasis& basis, const c10::Device& device,
                                          bool show_progress = true, int64_t stop_after = 0);

}  // namespace smd

#endif  // SMD_CORE_TRAIN_TRAINER_H_
