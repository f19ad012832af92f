#include "core/model/stae.h"

#include <cmath>

namespace smd {

torch::Tensor SinusoidalEmbedding(const torch::Tensor& positions, int dim) {
  const int half = dim / 2;
  const torch::TensorOptions options = torch::TensorOptions().device(positions.device());
  torch::Tensor freqs =
      torch::exp(-std::log(10000.0) * torch::arange(half, options.dtype(torch::kFloat32)) / half);
  torch::Tensor angles = positions.to(torch::kFloat32).unsqueeze(1) * freqs.unsqueeze(0);
  torch::Tensor out = torch::cat({torch::sin(angles), torch::cos(angles)}, 1);
  if (dim % 2 == 1) out = torch::nn::functional::pad(out, torch::nn::functional::PadFuncOptions({0, 1}));
  return out;
}

StaeImpl::StaeImpl(const StaeConfig& c) : config_(c) {
  const int rows = c.k + 2, d = c.latent;
  encoder_ = register_module("encoder", SpectralEncoder(rows, d, c.codec));
  decoder_ = register_module("decoder", SpectralDecoder(rows, d, c.codec));
  time_mlp_ = register_module(
      "time_mlp", torch::nn::Sequential(torch::nn::Linear(d, d), torch::nn::SiLU(),
                                        torch::nn::Linear(d, d)));
  phi_ = register_module("phi", torch::nn::Linear(c.shape_dim, d));
  psi_w_ = register_module("psi_w", torch::nn::Linear(d, d));
  psi_b_ = register_module("psi_b", torch::nn::Linear(d, d));
  {
    torch::NoGradGuard no_grad;
    psi_w_->weight.mul_(0.1);
    psi_w_->bias.fill_(1.0);
    psi_b_->weight.mul_(0.1);
    psi_b_->bias.zero_();
  }
  if (c.root_path) {
    root_in_ = register_module("root_in", torch::nn::Linear(6, d));
    root_out_ = register_module("root_out", torch::nn::Linear(d, 6));
    torch::NoGradGuard no_grad;
    root_out_->weight.zero_();
    root_out_->bias.zero_();
  }
  auto layer = torch::nn::TransformerEncoderLayer(
      torch::nn::TransformerEncoderLayerOptions(d, c.heads)
          .dim_feedforward(c.feedforward)
          .dropout(c.dropout)
          .activation(torch::kGELU));
  transformer_ = register_module(
      "transformer", torch::nn::TransformerEncoder(
                         torch::nn::TransformerEncoderOptions(layer, c.layers)));
  null_dynamic_ = register_parameter("null_dynamic", torch::randn({d}) * 0.02);
  null_shape_ = register_parameter("null_shape", torch::randn({c.shape_dim}) * 0.02);
  positions_ = register_buffer(
      "positions", SinusoidalEmbedding(torch::arange(c.max_frames + 1), d));
}

torch::Tensor StaeImpl::forward(const StaeInput& in) {
  const int64_t B = in.x_t.size(0), F = in.x_t.size(1), R = in.x_t.size(2);
  const int d = config_.latent;
  TORCH_CHECK(F <= config_.max_frames, "motion has ", F, " frames; the model allows ",
              config_.max_frames);
  TORCH_CHECK(R == config_.k + 2, "motion rows ", R, " != k + 2 = ", config_.k + 2);

  torch::Tensor h = encoder_(in.x_t.reshape({B * F, R, 3})).view({B, F, d});
  if (!root_in_.is_empty()) h = h + root_in_(in.x_t.slice(2, config_.k).reshape({B, F, 6}));

  torch::Tensor z_s = torch::where(in.keep_shape.unsqueeze(1), in.shape,
                                   null_shape_.unsqueeze(0).expand({B, -1}));
  torch::Tensor style = torch::silu(phi_(z_s));
  h = h * psi_w_(style).unsqueeze(1) + psi_b_(style).unsqueeze(1);

  torch::Tensor z_d = torch::where(in.keep_dynamic.unsqueeze(1), in.dynamic,
                                   null_dynamic_.unsqueeze(0).expand({B, -1}));
  torch::Tensor z_td = time_mlp_->forward(SinusoidalEmbedding(in.t, d)) + z_d;

  torch::Tensor tokens = torch::cat({z_td.unsqueeze(1), h}, 1) +
                         positions_.slice(0, 0, F + 1).unsqueeze(0);
  // The C++ transformer takes [S, B, E] and a key-padding mask that is true where a
  // token must be ignored.
  torch::Tensor ignore = torch::cat(
      {torch::zeros({B, 1}, in.frame_mask.options()), in.frame_mask.logical_not()}, 1);
  torch::Tensor out = transformer_->forward(tokens.transpose(0, 1), /*src_mask=*/{},
                                            /*src_key_padding_mask=*/ignore)
                          .transpose(0, 1);
  out = out.slice(1, 1).reshape({B * F, d});
  torch::Tensor x0 = decoder_(out).view({B, F, R, 3});
  if (root_out_.is_empty()) return x0;
  torch::Tensor root = x0.slice(2, config_.k) + root_out_(out).view({B, F, 2, 3});
  return torch::cat({x0.slice(2, 0, config_.k), root}, 2);
}

}  // namespace smd
