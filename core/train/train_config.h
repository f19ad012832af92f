// What `smd train` and `smd train-shape` do, as JSON config files over named presets:
//
//   { "preset": "cpu", "dataset": "out/data-procedural", "shape_model": "out/shape.smdshape",
//     "out": "out/train-cpu", "steps": 3000 }
//
// Keys override the preset; an unknown key is an error. Presets:
//   paper  Table 1: k = 1024, latent 256, 8 heads, 8 layers, feed-forward 1024, dropout 0.2,
//          Adam lr 1e-4, batch 32, T = 1000, loss weights 1, 1, 1, 50, 1e4
//   cpu    sized to train to a useful model on 2 CPU cores in about an hour: k = 256,
//          latent 256, 4 heads, 4 layers, feed-forward 512, dropout 0.1, codec channels
//          16/32 (half the authors'), AdamW lr 2e-4, batch 16, lengths 40-120 frames,
//          3000 steps
#ifndef SMD_CORE_TRAIN_TRAIN_CONFIG_H_
#define SMD_CORE_TRAIN_TRAIN_CONFIG_H_

#include <cstdint>
#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/model/model_config.h"
#include "core/train/losses.h"

namespace smd {

struct TrainConfig {
  std::string preset = "cpu";
  std::string dataset;      // dataset directory (smd data build)
  std::string shape_model;  // .smdshape (smd train-shape)
  std::string out;          // run directory: checkpoint, metrics.jsonl, model.smdmodel
  // Optional TorchScript text encoder (core/model/torchscript_text_encoder.h) used, frozen,
  // instead of the trained one; its width sets model.external_text_dim.
  std::string external_text_encoder;
  // Optional checkpoint of an earlier run (its run directory's checkpoint.smdckpt) whose
  // networks a new run starts from instead of random weights: a fine-tune. Its model and
  // vocabulary must match this run's. Ignored once this run has a checkpoint of its own.
  std::string init;
  StaeConfig model;
  int diffusion_steps = 1000;
  // The noise schedule's log-SNR shift (core/diffusion/noise_schedule.h); 1 is the plain
  // cosine schedule. Written into the bundle, so that sampling uses the same schedule.
  double noise_shift = 1.0;
  int batch = 16;
  int64_t steps = 3000;
  std::string optimizer = "adamw";  // "adam" or "adamw"
  float lr = 2e-4f;
  float weight_decay = 0.01f;       // AdamW only
  int64_t warmup_steps = 200;        // linear learning-rate warm-up
  float grad_clip = 1.0f;           // max global L2 norm; 0 disables
  float ema_decay = 0.998f;
  int64_t checkpoint_every = 250;
  int64_t validate_every = 250;
  int validation_batches = 8;
  int log_every = 10;
  uint64_t seed = 1;
  float drop_dynamic = 0.1f;  // probability of masking each condition in training
  float drop_shape = 0.1f;
  float text_fraction = 0.5f;  // samples conditioned on text; the rest on their action
  float word_dropout = 0.05f;  // words replaced by <unk>, so unknown words are familiar
  // WordNet paraphrases added per training caption (core/text/caption_paraphraser.h), so
  // the text encoder learns words beyond the captions' own; 0: none. Needs WordNet.
  int paraphrases = 0;
  int min_frames = 40;
  int max_frames = 120;
  LossWeights weights;
};

struct ShapeTrainConfig {
  std::string preset = "cpu";
  std::string dataset;
  std::string out;  // run directory: metrics.jsonl, shape.smdshape
  ShapeAutoencoderConfig model;
  int bodies_per_batch = 32;  // distinct subjects per batch (the contrastive negatives)
  int64_t steps = 3000;
  float lr = 1e-3f;
  float temperature = 0.2f;  // InfoNCE, the authors' value
  float contrast_weight = 1.0f;
  // L_mesh is in m^2 per vertex, ~1e-5 for a good fit, while the contrastive term is O(1):
  // 1e4 puts the reconstruction in cm^2 so neither term drowns the other.
  float mesh_weight = 1e4f;
  int log_every = 25;
  uint64_t seed = 1;
};

// The preset named `name` ("paper" or "cpu"); INVALID_ARGUMENT otherwise.
absl::StatusOr<TrainConfig> TrainPreset(absl::string_view name);
absl::StatusOr<ShapeTrainConfig> ShapeTrainPreset(absl::string_view name);

// The config file's "preset" (default "cpu"), then its other keys. INVALID_ARGUMENT naming
// `source` and the key on unknown keys, wrong types or invalid model sizes. Whether the
// run can start (paths given, ranges) is Validate*'s job, after command-line overrides.
absl::StatusOr<TrainConfig> ParseTrainConfig(absl::string_view json, absl::string_view source);
absl::StatusOr<ShapeTrainConfig> ParseShapeTrainConfig(absl::string_view json,
                                                       absl::string_view source);
std::string TrainConfigToJson(const TrainConfig& config);
std::string ShapeTrainConfigToJson(const ShapeTrainConfig& config);
absl::Status ValidateTrainConfig(const TrainConfig& config);
absl::Status ValidateShapeTrainConfig(const ShapeTrainConfig& config);

}  // namespace smd

#endif  // SMD_CORE_TRAIN_TRAIN_CONFIG_H_
