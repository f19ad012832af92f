#include "core/model/shape_autoencoder.h"

namespace smd {

ShapeAutoencoderImpl::ShapeAutoencoderImpl(const ShapeAutoencoderConfig& c) : config_(c) {
  encoder_ = register_module("encoder", SpectralEncoder(c.k, c.latent, c.codec));
  decoder_ = register_module("decoder", SpectralDecoder(c.k, c.latent, c.codec));
}

torch::Tensor ShapeAutoencoderImpl::Encode(const torch::Tensor& coefficients) {
  return encoder_(coefficients);
}

torch::Tensor ShapeAutoencoderImpl::Decode(const torch::Tensor& embedding) {
  return decoder_(embedding);
}

}  // namespace smd
