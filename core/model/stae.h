// The Spectral-Temporal Autoencoder, SMD's denoiser (paper §3.3, Figure 4). It predicts x0
// (Eq. 8) from a noisy motion x_t, the timestep, a dynamic-condition embedding (text or
// action, core/model/dynamic_encoder.h) and a shape embedding (shape_autoencoder.h):
//
//   frames:  h_f = SpectralEncoder(x_t[f])                        per frame, [B, F, d]
//   shape:   h_f = h_f * psi_w(phi(z_s)) + psi_b(phi(z_s))         stylization block
//   token:   z_td = MLP(sinusoid(t)) + z_d                         placed first
//   tokens:  [z_td, h_1 .. h_F] + positional encoding -> Transformer encoder (masked)
//   out:     x0_f = SpectralDecoder(token_f)                       [B, F, k + 2, 3]
//
// With config.root_path (model_config.h says why) a frame's two root rows also enter its
// features, h_f += W_in root(x_t[f]), and leave by their own head, root(x0_f) +=
// W_out token_f; W_out starts at zero, so such a model starts as one without the path.
//
// The stylization block is applied to the frame features, as in the paper's figure (the
// authors' code applies it to every token; METHOD-NOTES allows either): the shape is a
// property of each frame's mesh, not of the step token. psi_w's bias starts at 1 so the
// block starts as the identity on the features.
//
// Conditions are masked per row by replacing the embedding with a learned null embedding
// (`keep_dynamic` / `keep_shape` false), which is how training drops conditions and how
// guidance computes its unconditional rows. Padded frames (frame_mask false) are excluded
// from attention, so they never change the valid frames' outputs.
#ifndef SMD_CORE_MODEL_STAE_H_
#define SMD_CORE_MODEL_STAE_H_

#include <torch/torch.h>

#include "core/model/model_config.h"
#include "core/model/spectral_codec.h"

namespace smd {

struct StaeInput {
  torch::Tensor x_t;           // [B, F, k + 2, 3] float, normalised (core/model/normalizer.h)
  torch::Tensor t;             // [B] int64 timesteps in [1, T]
  torch::Tensor frame_mask;    // [B, F] bool, true for real frames
  torch::Tensor dynamic;       // [B, latent] dynamic-condition embedding
  torch::Tensor keep_dynamic;  // [B] bool
  torch::Tensor shape;         // [B, shape_dim] shape embedding z_s
  torch::Tensor keep_shape;    // [B] bool
};

// Sinusoidal embedding of positions or timesteps: [N] -> [N, dim].
torch::Tensor SinusoidalEmbedding(const torch::Tensor& positions, int dim);

class StaeImpl : public torch::nn::Module {
 public:
  explicit StaeImpl(const StaeConfig& config);
  torch::Tensor forward(const StaeInput& input);  // -> x0 [B, F, k + 2, 3]
  const StaeConfig& config() const { return config_; }

 private:
  StaeConfig config_;
  SpectralEncoder encoder_{nullptr};
  SpectralDecoder decoder_{nullptr};
  torch::nn::Sequential time_mlp_{nullptr};
  torch::nn::Linear phi_{nullptr}, psi_w_{nullptr}, psi_b_{nullptr};
  torch::nn::Linear root_in_{nullptr}, root_out_{nullptr};  // config.root_path only
  torch::nn::TransformerEncoder transformer_{nullptr};
  torch::Tensor null_dynamic_, null_shape_;  // parameters
  torch::Tensor positions_;                  // buffer [max_frames + 1, latent]
};
TORCH_MODULE(Stae);

}  // namespace smd

#endif  // SMD_CORE_MODEL_STAE_H_
