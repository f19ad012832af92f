// The dynamic condition z_d of paper §3.4: an action class through a trainable table, or
// a text through smd's own text encoder, trained with the denoiser (CLIP, the paper's
// choice, is not available to smd; an exported CLIP text tower can still be plugged in,
// see torchscript_text_encoder.h). Both give [B, latent], the width of the z_td token.
//
// The trained text encoder: word embeddings (text_vocabulary.h) + sinusoidal positions ->
// a small Transformer encoder over the words (padding masked) -> mean over the words ->
// Linear to the latent width.
#ifndef SMD_CORE_MODEL_DYNAMIC_ENCODER_H_
#define SMD_CORE_MODEL_DYNAMIC_ENCODER_H_

#include <torch/torch.h>

#include "core/model/model_config.h"

namespace smd {

class DynamicEncoderImpl : public torch::nn::Module {
 public:
  // vocab_size: TextVocabulary::size(); ignored when config.external_text_dim > 0.
  DynamicEncoderImpl(const StaeConfig& config, int64_t vocab_size);

  torch::Tensor EncodeActions(const torch::Tensor& action_ids);  // [B] int64 -> [B, latent]
  // tokens [B, L] int64, 0 = padding, each row with at least one token -> [B, latent].
  torch::Tensor EncodeTokens(const torch::Tensor& tokens);
  // features [B, external_text_dim] from an external text encoder -> [B, latent].
  torch::Tensor ProjectExternal(const torch::Tensor& features);

 private:
  torch::nn::Embedding actions_{nullptr};
  torch::nn::Embedding words_{nullptr};
  torch::nn::TransformerEncoder text_{nullptr};
  torch::nn::Linear text_out_{nullptr};
  torch::nn::Linear external_out_{nullptr};
  int text_width_;
};
TORCH_MODULE(DynamicEncoder);

}  // namespace smd

#endif  // SMD_CORE_MODEL_DYNAMIC_ENCODER_H_
