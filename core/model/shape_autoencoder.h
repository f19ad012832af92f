// The shape autoencoder of paper §3.4: the STAE's spectral encoder and decoder without the
// transformer. It maps a body mesh in any pose (canonical: pelvis-centred, root rotation
// removed, as k normalised coefficients) to an embedding z_s, and z_s back to the same
// body's T-pose mesh. Trained on its own (core/train/shape_trainer.h) with the mesh loss
// and the contrastive loss of Eq. 12-14, then frozen: its encoder gives the STAE's shape
// condition.
//
//   ShapeAutoencoder sae(config);
//   torch::Tensor z = sae->Encode(coefficients);    // [B, k, 3] -> [B, latent]
//   torch::Tensor tpose = sae->Decode(z);           // [B, latent] -> [B, k, 3]
#ifndef SMD_CORE_MODEL_SHAPE_AUTOENCODER_H_
#define SMD_CORE_MODEL_SHAPE_AUTOENCODER_H_

#include <torch/torch.h>

#include "core/model/model_config.h"
#include "core/model/spectral_codec.h"

namespace smd {

class ShapeAutoencoderImpl : public torch::nn::Module {
 public:
  explicit ShapeAutoencoderImpl(const ShapeAutoencoderConfig& config);
  torch::Tensor Encode(const torch::Tensor& coefficients);
  torch::Tensor Decode(const torch::Tensor& embedding);
  const ShapeAutoencoderConfig& config() const { return config_; }

 private:
  ShapeAutoencoderConfig config_;
  SpectralEncoder encoder_{nullptr};
  SpectralDecoder decoder_{nullptr};
};
TORCH_MODULE(ShapeAutoencoder);

}  // namespace smd

#endif  // SMD_CORE_MODEL_SHAPE_AUTOENCODER_H_
