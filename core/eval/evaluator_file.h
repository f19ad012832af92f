// The motion evaluator as one file (.smdeval, an array file: core/util/array_file.h): its
// networks (core/eval/evaluator_networks.h), their config, the vocabulary of its text
// encoder, the action names of its classifier, the reference skeleton its features are
// retargeted onto (core/eval/motion_features.h) and the feature statistics it normalises
// by. Checksummed and versioned; loads onto any device.
//
//   SMD_ASSIGN_OR_RETURN(MotionEvaluator e, LoadMotionEvaluator("models/smd-evaluator.smdeval", device));
//   torch::Tensor z_motion = e.EmbedMotions(features, lengths);   // [B, E]
//   torch::Tensor z_text = e.EmbedTexts({"a person walks forward"});
#ifndef SMD_CORE_EVAL_EVALUATOR_FILE_H_
#define SMD_CORE_EVAL_EVALUATOR_FILE_H_

#include <cstdint>
#include <string>
#include <vector>

#include <torch/torch.h>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/eval/embedding_metrics.h"
#include "core/eval/evaluator_networks.h"
#include "core/eval/motion_features.h"
#include "core/model/text_vocabulary.h"

namespace smd {

inline constexpr char kEvaluatorMagic[] = "SMDEVALR";
inline constexpr uint32_t kEvaluatorVersion = 1;

struct MotionEvaluator {
  EvaluatorConfig config;
  TextVocabulary vocabulary;              // config.vocabulary_size == vocabulary.size()
  std::vector<std::string> action_names;  // config.num_actions of them
  FeatureSkeleton skeleton;
  torch::Tensor feature_mean, feature_std;  // [feature_dim] float32, std > 0
  MovementEncoder movement{nullptr};
  MotionEncoder motion{nullptr};
  TextEncoder text{nullptr};
  ActionClassifier classifier{nullptr};
  std::string training;  // JSON: how it was trained (data, steps, losses); "{}" if unknown

  // features [B, T, D] as MotionFeatures gives them (not normalised), T a multiple of
  // kMovementStride; lengths [B] frames in [1, T] -> unit embeddings [B, E]. No gradient.
  torch::Tensor EmbedMotions(const torch::Tensor& features, const torch::Tensor& lengths);
  // What the networks read: features [B, T, D] scaled by the feature statistics, zero past
  // each row's length (the padding the movement encoder was trained with), on the
  // evaluator's device.
  torch::Tensor Normalize(const torch::Tensor& features, const torch::Tensor& lengths) const;
  // The same for motions of different lengths, each [T_i, D] (T_i >= kMovementStride):
  // padded into one batch, each cut to its first T_i rounded down to kMovementStride
  // frames, embedded `batch` at a time -> [motions, E] on the evaluator's device.
  // REQUIRES: every width kMotionFeatureWidth, every T_i >= kMovementStride.
  torch::Tensor EmbedFeatureRows(const std::vector<FeatureRows>& motions, int batch = 256);
  // The classifier's most likely action index [B] int64 for unit embeddings [B, E]. No gradient.
  torch::Tensor Classify(const torch::Tensor& embeddings);
  // -> unit embeddings [texts, E], tokenised as the model's text encoder does. No gradient.
  torch::Tensor EmbedTexts(const std::vector<std::string>& texts);
  // The token ids [texts, max_words] int64 (0-padded) on the evaluator's device.
  torch::Tensor Tokens(const std::vector<std::string>& texts) const;
  // The networks' device.
  c10::Device device() const;
};

// A new, untrained evaluator: networks of `config` on `device` (initial weights from
// LibTorch's global generator: seed it first for a repeatable evaluator), mean 0 and std 1.
// INVALID_ARGUMENT if a size in `config` is below 1, feature_dim is not
// kMotionFeatureWidth, or the vocabulary or action names do not have the config's sizes.
absl::StatusOr<MotionEvaluator> NewMotionEvaluator(const EvaluatorConfig& config, TextVocabulary vocabulary,
                                                   std::vector<std::string> action_names,
                                                   const FeatureSkeleton& skeleton, const c10::Device& device);

// Embeddings [B, E] (any device and float dtype) as the metrics read them
// (core/eval/embedding_metrics.h).
Embeddings ToEmbeddings(const torch::Tensor& embeddings);

absl::Status SaveMotionEvaluator(MotionEvaluator& evaluator, const std::string& path);
// In eval mode on `device`. NOT_FOUND if missing; DATA_LOSS naming `path` for a bad file or
// pieces that do not fit together; FAILED_PRECONDITION for another format version.
absl::StatusOr<MotionEvaluator> LoadMotionEvaluator(const std::string& path, const c10::Device& device);

}  // namespace smd

#endif  // SMD_CORE_EVAL_EVALUATOR_FILE_H_
