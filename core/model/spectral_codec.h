// The per-frame spectral encoder and decoder shared by the STAE denoiser and the shape
// autoencoder (paper Figure 4; layer sizes in METHOD-NOTES "Denoiser"). A frame is its
// rows (k coefficients, plus the root rotation and translation for the denoiser) times 3
// axes; the axes are the convolution's channels and the rows its length, so the
// convolutions mix neighbouring frequencies and the fully connected layers mix all rows.
//
//   SpectralEncoder enc(k + 2, 256, config.codec);
//   at::Tensor z = enc(x);                      // [M, k + 2, 3] -> [M, 256]
//   SpectralDecoder dec(k + 2, 256, config.codec);
//   at::Tensor y = dec(z);                      // [M, 256] -> [M, k + 2, 3]
#ifndef SMD_CORE_MODEL_SPECTRAL_CODEC_H_
#define SMD_CORE_MODEL_SPECTRAL_CODEC_H_

#include <torch/torch.h>

#include "core/model/model_config.h"

namespace smd {

class SpectralEncoderImpl : public torch::nn::Module {
 public:
  SpectralEncoderImpl(int rows, int latent, const SpectralCodecConfig& config);
  torch::Tensor forward(const torch::Tensor& x);  // [M, rows, 3] -> [M, latent]

 private:
  torch::nn::Conv1d conv1_{nullptr}, conv2_{nullptr};
  torch::nn::Linear fc1_{nullptr}, fc2_{nullptr}, out_{nullptr};
};
TORCH_MODULE(SpectralEncoder);

class SpectralDecoderImpl : public torch::nn::Module {
 public:
  SpectralDecoderImpl(int rows, int latent, const SpectralCodecConfig& config);
  torch::Tensor forward(const torch::Tensor& z);  // [M, latent] -> [M, rows, 3]

 private:
  int channels2_, rows2_;
  torch::nn::Linear in_{nullptr}, fc2_{nullptr}, fc1_{nullptr};
  torch::nn::Conv1d conv2_{nullptr}, conv1_{nullptr};
};
TORCH_MODULE(SpectralDecoder);

}  // namespace smd

#endif  // SMD_CORE_MODEL_SPECTRAL_CODEC_H_
