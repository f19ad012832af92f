#include "core/model/spectral_codec.h"

namespace smd {
namespace {

torch::nn::Conv1d SameConv(int in, int out, int kernel) {
  return torch::nn::Conv1d(torch::nn::Conv1dOptions(in, out, kernel).padding(kernel / 2));
}

}  // namespace

SpectralEncoderImpl::SpectralEncoderImpl(int rows, int latent, const SpectralCodecConfig& c) {
  conv1_ = register_module("conv1", SameConv(3, c.channels1, c.kernel));
  fc1_ = register_module("fc1", torch::nn::Linear(rows, c.rows1));
  conv2_ = register_module("conv2", SameConv(c.channels1, c.channels2, c.kernel));
  fc2_ = register_module("fc2", torch::nn::Linear(c.rows1, c.rows2));
  out_ = register_module("out", torch::nn::Linear(c.channels2 * c.rows2, latent));
}

torch::Tensor SpectralEncoderImpl::forward(const torch::Tensor& x) {
  torch::Tensor h = x.transpose(1, 2);  // [M, 3, rows]: axes as channels
  h = torch::elu(fc1_(conv1_(h)));      // [M, c1, r1]
  h = torch::elu(fc2_(conv2_(h)));      // [M, c2, r2]
  return out_(h.flatten(1));
}

SpectralDecoderImpl::SpectralDecoderImpl(int rows, int latent, const SpectralCodecConfig& c)
    : channels2_(c.channels2), rows2_(c.rows2) {
  in_ = register_module("expand", torch::nn::Linear(latent, c.channels2 * c.rows2));
  fc2_ = register_module("fc2", torch::nn::Linear(c.rows2, c.rows1));
  conv2_ = register_module("conv2", SameConv(c.channels2, c.channels1, c.kernel));
  fc1_ = register_module("fc1", torch::nn::Linear(c.rows1, rows));
  conv1_ = register_module("conv1", SameConv(c.channels1, 3, c.kernel));
}

torch::Tensor SpectralDecoderImpl::forward(const torch::Tensor& z) {
  torch::Tensor h = torch::elu(in_(z)).view({z.size(0), channels2_, rows2_});
  h = torch::elu(conv2_(fc2_(h)));  // [M, c1, r1]
  h = conv1_(fc1_(h));              // [M, 3, rows]: no final activation
  return h.transpose(1, 2);
}

}  // namespace smd
