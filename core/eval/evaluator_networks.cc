#include "core/eval/evaluator_networks.h"

#include <torch/nn/utils/rnn.h>

namespace smd {
namespace {

namespace F = torch::nn::functional;

torch::nn::Conv1dOptions Halving(int in, int out) {
  return torch::nn::Conv1dOptions(in, out, 4).stride(2).padding(1);
}

torch::nn::ConvTranspose1dOptions Doubling(int in, int out) {
  return torch::nn::ConvTranspose1dOptions(in, out, 4).stride(2).padding(1);
}

torch::nn::Sequential Head(int in, int hidden, int out) {
  return torch::nn::Sequential(torch::nn::Linear(in, hidden),
                               torch::nn::LeakyReLU(torch::nn::LeakyReLUOptions().negative_slope(0.2)),
                               torch::nn::Linear(hidden, out));
}

torch::Tensor LeakyRelu(const torch::Tensor& x) {
  return F::leaky_relu(x, F::LeakyReLUFuncOptions().negative_slope(0.2));
}

// The last hidden state of both directions of a one-layer bidirectional GRU over the first
// lengths[b] steps of each row of x [B, T, C]: [B, 2H].
torch::Tensor FinalStates(torch::nn::GRU& gru, const torch::Tensor& x, const torch::Tensor& lengths) {
  namespace rnn = torch::nn::utils::rnn;
  rnn::PackedSequence packed = rnn::pack_padded_sequence(x, lengths.to(torch::kCPU).to(torch::kInt64),
                                                         /*batch_first=*/true, /*enforce_sorted=*/false);
  // The hidden state comes back in the rows' own order (LibTorch undoes the sort).
  torch::Tensor h = std::get<1>(gru->forward_with_packed_input(packed));  // [2, B, H]
  return torch::cat({h[0], h[1]}, 1);
}

torch::nn::GRU BidirectionalGru(int in, int hidden) {
  return torch::nn::GRU(torch::nn::GRUOptions(in, hidden).batch_first(true).bidirectional(true));
}

}  // namespace

MovementEncoderImpl::MovementEncoderImpl(const EvaluatorConfig& c) {
  conv1_ = register_module("conv1", torch::nn::Conv1d(Halving(c.feature_dim, c.movement_width)));
  conv2_ = register_module("conv2", torch::nn::Conv1d(Halving(c.movement_width, c.movement_width)));
  out_ = register_module("out", torch::nn::Linear(c.movement_width, c.movement_width));
}

torch::Tensor MovementEncoderImpl::Encode(const torch::Tensor& features) {
  torch::Tensor x = LeakyRelu(conv1_->forward(features.transpose(1, 2)));
  x = LeakyRelu(conv2_->forward(x));
  return out_->forward(x.transpose(1, 2));
}

MovementDecoderImpl::MovementDecoderImpl(const EvaluatorConfig& c) {
  deconv1_ = register_module("deconv1", torch::nn::ConvTranspose1d(Doubling(c.movement_width, c.movement_width)));
  deconv2_ = register_module("deconv2", torch::nn::ConvTranspose1d(Doubling(c.movement_width, c.feature_dim)));
  out_ = register_module("out", torch::nn::Linear(c.feature_dim, c.feature_dim));
}

torch::Tensor MovementDecoderImpl::Decode(const torch::Tensor& codes) {
  torch::Tensor x = LeakyRelu(deconv1_->forward(codes.transpose(1, 2)));
  x = deconv2_->forward(x);
  return out_->forward(x.transpose(1, 2));
}

MotionEncoderImpl::MotionEncoderImpl(const EvaluatorConfig& c) {
  in_ = register_module("in", torch::nn::Linear(c.movement_width, c.motion_hidden));
  gru_ = register_module("gru", BidirectionalGru(c.motion_hidden, c.motion_hidden));
  out_ = register_module("out", Head(2 * c.motion_hidden, c.motion_hidden, c.embedding));
}

torch::Tensor MotionEncoderImpl::Embed(const torch::Tensor& codes, const torch::Tensor& lengths) {
  torch::Tensor z = out_->forward(FinalStates(gru_, in_->forward(codes), lengths));
  return F::normalize(z, F::NormalizeFuncOptions().dim(1));
}

TextEncoderImpl::TextEncoderImpl(const EvaluatorConfig& c) {
  words_ = register_module("words", torch::nn::Embedding(
                                        torch::nn::EmbeddingOptions(c.vocabulary_size, c.word_dim).padding_idx(0)));
  gru_ = register_module("gru", BidirectionalGru(c.word_dim, c.text_hidden));
  out_ = register_module("out", Head(2 * c.text_hidden, c.text_hidden, c.embedding));
}

torch::Tensor TextEncoderImpl::Embed(const torch::Tensor& tokens) {
  torch::Tensor t = tokens.clone();
  torch::Tensor lengths = (t != 0).sum(1);
  // An empty text: one unknown word (id 1), so that the GRU has a step to read.
  t.index_put_({lengths == 0, 0}, 1);
  lengths = lengths.clamp_min(1);
  torch::Tensor z = out_->forward(FinalStates(gru_, words_->forward(t), lengths));
  return F::normalize(z, F::NormalizeFuncOptions().dim(1));
}

ActionClassifierImpl::ActionClassifierImpl(const EvaluatorConfig& c) {
  mlp_ = register_module("mlp", Head(c.embedding, c.embedding, c.num_actions));
}

torch::Tensor ActionClassifierImpl::Logits(const torch::Tensor& embedding) { return mlp_->forward(embedding); }

torch::Tensor ContrastiveLoss(const torch::Tensor& motion, const torch::Tensor& text, double temperature,
                              const torch::Tensor& same) {
  torch::Tensor logits = motion.matmul(text.t()) / temperature;
  const int64_t B = motion.size(0);
  const torch::Tensor diagonal = torch::eye(B, torch::TensorOptions().dtype(torch::kBool).device(motion.device()));
  if (same.defined()) {
    logits = logits.masked_fill(same.to(torch::kBool) & ~diagonal, -1e9);
  }
  const torch::Tensor target = torch::arange(B, torch::TensorOptions().dtype(torch::kInt64).device(motion.device()));
  return 0.5 * (F::cross_entropy(logits, target) + F::cross_entropy(logits.t(), target));
}

}  // namespace smd
