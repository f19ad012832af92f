// The networks of the motion evaluator, after Guo et al. 2022 ("Generating Diverse and
// Natural 3D Human Motions from Text", the evaluator behind HumanML3D's FID and
// R-precision), sized for smd's data:
//
//   movement encoder   temporal convolutions over the motion features (core/eval/
//                      motion_features.h), normalised: [B, T, 263] -> movement codes
//                      [B, T / 4, W]; pre-trained as an autoencoder with the decoder below
//   motion encoder     a bidirectional GRU over the movement codes -> embedding [B, E]
//   text encoder       word embeddings (the evaluator's own vocabulary, tokenised as the
//                      model's: core/model/text_vocabulary.h) and a bidirectional GRU -> [B, E]
//   action classifier  an MLP on the motion embedding -> action logits [B, A]
//
// Embeddings are L2-normalised, so that distances (R-precision, MM-Dist, diversity) and the
// contrastive loss (in-batch negatives, ContrastiveLoss below) read the same geometry.
// Padded frames and words are excluded by length, not by masking values.
//
//   MotionEncoder motion(config);
//   torch::Tensor z = motion->Embed(movement->Encode(features), lengths / 4);  // [B, E]
#ifndef SMD_CORE_EVAL_EVALUATOR_NETWORKS_H_
#define SMD_CORE_EVAL_EVALUATOR_NETWORKS_H_

#include <cstdint>

#include <torch/torch.h>

namespace smd {

struct EvaluatorConfig {
  int feature_dim = 263;     // core/eval/motion_features.h's kMotionFeatureWidth
  // Half of Guo et al.'s widths: smd's data is far smaller than HumanML3D, and these keep
  // the shipped file at a few MB and 1,000 motions' embedding within seconds on 2 cores.
  int movement_width = 128;  // convolution channels and movement code width
  int motion_hidden = 128;   // GRU width per direction
  int word_dim = 64;
  int text_hidden = 128;
  int embedding = 128;
  int max_words = 32;
  int vocabulary_size = 2;   // TextVocabulary::size(): pad and unknown at least
  int num_actions = 1;
};

// The movement codes' frame rate divides the features' by this (two stride-2 convolutions).
inline constexpr int kMovementStride = 4;

// The movement codes' lengths [B] of feature windows `frames` [B] long: a quarter, at least 1.
inline torch::Tensor MovementLengths(const torch::Tensor& frames) {
  return torch::div(frames, kMovementStride, "floor").clamp_min(1);
}

class MovementEncoderImpl : public torch::nn::Module {
 public:
  explicit MovementEncoderImpl(const EvaluatorConfig& config);
  // features [B, T, D] -> codes [B, T / 4, W] (T a multiple of 4).
  torch::Tensor Encode(const torch::Tensor& features);

 private:
  torch::nn::Conv1d conv1_{nullptr}, conv2_{nullptr};
  torch::nn::Linear out_{nullptr};
};
TORCH_MODULE(MovementEncoder);

class MovementDecoderImpl : public torch::nn::Module {
 public:
  explicit MovementDecoderImpl(const EvaluatorConfig& config);
  // codes [B, T / 4, W] -> features [B, T, D].
  torch::Tensor Decode(const torch::Tensor& codes);

 private:
  torch::nn::ConvTranspose1d deconv1_{nullptr}, deconv2_{nullptr};
  torch::nn::Linear out_{nullptr};
};
TORCH_MODULE(MovementDecoder);

class MotionEncoderImpl : public torch::nn::Module {
 public:
  explicit MotionEncoderImpl(const EvaluatorConfig& config);
  // codes [B, T', W], lengths [B] int64 in [1, T'] -> unit embeddings [B, E]; codes past a
  // row's length do not change its embedding.
  torch::Tensor Embed(const torch::Tensor& codes, const torch::Tensor& lengths);

 private:
  torch::nn::Linear in_{nullptr};
  torch::nn::GRU gru_{nullptr};
  torch::nn::Sequential out_{nullptr};
};
TORCH_MODULE(MotionEncoder);

class TextEncoderImpl : public torch::nn::Module {
 public:
  explicit TextEncoderImpl(const EvaluatorConfig& config);
  // tokens [B, L] int64 (TextVocabulary ids, 0 = padding after the words) -> unit
  // embeddings [B, E]. A row of padding only is read as one unknown word.
  torch::Tensor Embed(const torch::Tensor& tokens);

 private:
  torch::nn::Embedding words_{nullptr};
  torch::nn::GRU gru_{nullptr};
  torch::nn::Sequential out_{nullptr};
};
TORCH_MODULE(TextEncoder);

class ActionClassifierImpl : public torch::nn::Module {
 public:
  explicit ActionClassifierImpl(const EvaluatorConfig& config);
  // motion embeddings [B, E] -> logits [B, A].
  torch::Tensor Logits(const torch::Tensor& embedding);

 private:
  torch::nn::Sequential mlp_{nullptr};
};
TORCH_MODULE(ActionClassifier);

// The symmetric in-batch contrastive loss (InfoNCE) of matched pairs: row i of `motion`
// [B, E] goes with row i of `text` [B, E] (both unit), every other row is a negative.
// `same` [B, B] bool, optional: pairs that must not count as negatives (the same caption
// twice in a batch). Scalar.
torch::Tensor ContrastiveLoss(const torch::Tensor& motion, const torch::Tensor& text,
                              double temperature, const torch::Tensor& same = {});

}  // namespace smd

#endif  // SMD_CORE_EVAL_EVALUATOR_NETWORKS_H_
