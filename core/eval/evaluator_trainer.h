// Training the motion evaluator (core/eval/evaluator_file.h) by Guo et al.'s recipe, on
// real and procedural motion only (never on generated motion):
//
//  1. the feature statistics of the training frames (the evaluator normalises by them);
//  2. the movement autoencoder: encoder and decoder (core/eval/evaluator_networks.h)
//     trained to reconstruct normalised feature windows (smooth L1 over valid frames);
//  3. the movement encoder frozen, the motion and text encoders trained contrastively on
//     matched (window, caption) pairs with in-batch negatives (captions repeated in a batch
//     are not each other's negatives), and the action classifier on the motion embedding
//     (cross-entropy, clips with an action only).
//
// Batches are windows of `window` frames (a multiple of kMovementStride) drawn from random
// clips at random starts, shorter clips padded with their length kept, one random caption
// each: all from mt19937 seeded by config.seed, so that the same clips and config give the
// same evaluator.
//
//   SMD_ASSIGN_OR_RETURN(EvaluatorTrainReport r, TrainMotionEvaluator(train, test, config, &evaluator, true));
#ifndef SMD_CORE_EVAL_EVALUATOR_TRAINER_H_
#define SMD_CORE_EVAL_EVALUATOR_TRAINER_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/eval/evaluator_file.h"
#include "core/eval/motion_features.h"

namespace smd {

// One clip as the evaluator learns from it.
struct EvaluatorClip {
  std::string id;
  int action = -1;                    // index into the evaluator's action names; -1: none
  std::vector<std::string> captions;  // at least one
  FeatureRows features;               // [T, kMotionFeatureWidth], T >= kMovementStride
};

struct EvaluatorTrainConfig {
  int window = 64;  // frames (3.2 s at 20 fps)
  int batch = 32;
  int autoencoder_steps = 1500;
  int steps = 3000;  // contrastive and classifier
  double lr = 2e-4;
  double temperature = 0.1;
  double action_weight = 0.5;
  uint32_t seed = 1;
};

struct EvaluatorTrainReport {
  double reconstruction = 0;  // the autoencoder's last loss (smooth L1, normalised units)
  double contrastive = 0;     // the last contrastive loss
  double action = 0;          // the last classifier loss
  // On `test`, one window per clip (its start) with its first caption:
  double test_top3 = 0;              // R-precision top-3 over batches of 32 (when >= 32 clips)
  double test_action_accuracy = 0;   // clips with an action
};

// Trains `evaluator` (from NewMotionEvaluator, on any device) in place. INVALID_ARGUMENT for
// a bad config (window not a positive multiple of kMovementStride, batch < 2, negative
// steps, lr or temperature not positive), fewer than 2 training clips, a clip without
// captions, features of another width or shorter than kMovementStride frames, or an action
// outside the evaluator's.
absl::StatusOr<EvaluatorTrainReport> TrainMotionEvaluator(const std::vector<EvaluatorClip>& train,
                                                          const std::vector<EvaluatorClip>& test,
                                                          const EvaluatorTrainConfig& config,
                                                          MotionEvaluator* evaluator, bool show_progress);

}  // namespace smd

#endif  // SMD_CORE_EVAL_EVALUATOR_TRAINER_H_
