#include "core/model/dynamic_encoder.h"

#include "core/model/stae.h"

namespace smd {

DynamicEncoderImpl::DynamicEncoderImpl(const StaeConfig& c, int64_t vocab_size)
    : text_width_(c.text_width) {
  actions_ = register_module("actions", torch::nn::Embedding(c.num_actions, c.latent));
  if (c.external_text_dim > 0) {
    external_out_ =
        register_module("external_out", torch::nn::Linear(c.external_text_dim, c.latent));
    return;
  }
  words_ = register_module(
      "words", torch::nn::Embedding(torch::nn::EmbeddingOptions(vocab_size, c.text_width)
                                        .padding_idx(0)));
  auto layer = torch::nn::TransformerEncoderLayer(
      torch::nn::TransformerEncoderLayerOptions(c.text_width, c.text_heads)
          .dim_feedforward(2 * c.text_width)
          .dropout(c.dropout)
          .activation(torch::kGELU));
  text_ = register_module("text", torch::nn::TransformerEncoder(
                                      torch::nn::TransformerEncoderOptions(layer, c.text_layers)));
  text_out_ = register_module("text_out", torch::nn::Linear(c.text_width, c.latent));
}

torch::Tensor DynamicEncoderImpl::EncodeActions(const torch::Tensor& action_ids) {
  return actions_(action_ids);
}

torch::Tensor DynamicEncoderImpl::EncodeTokens(const torch::Tensor& tokens) {
  TORCH_CHECK(!words_.is_empty(), "this model embeds text with an external encoder");
  const int64_t L = tokens.size(1);
  torch::Tensor valid = tokens.ne(0);  // [B, L]
  torch::Tensor h = words_(tokens) +
                    SinusoidalEmbedding(torch::arange(L, tokens.options()), text_width_)
                        .unsqueeze(0);
  h = text_->forward(h.transpose(0, 1), {}, valid.logical_not()).transpose(0, 1);
  torch::Tensor w = valid.unsqueeze(2).to(h.dtype());
  torch::Tensor pooled = (h * w).sum(1) / w.sum(1).clamp_min(1.0);
  return text_out_(pooled);
}

torch::Tensor DynamicEncoderImpl::ProjectExternal(const torch::Tensor& features) {
  TORCH_CHECK(!external_out_.is_empty(), "this model has no external text encoder");
  return external_out_(features);
}

}  // namespace smd
