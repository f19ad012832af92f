#include "core/train/ema.h"

namespace smd {

void CopyWeights(torch::nn::Module& ema, const torch::nn::Module& model) {
  UpdateEma(ema, model, 0.0);
}

void UpdateEma(torch::nn::Module& ema, const torch::nn::Module& model, double decay) {
  torch::NoGradGuard no_grad;
  auto target = ema.named_parameters();
  for (const auto& p : model.named_parameters()) {
    target[p.key()].mul_(decay).add_(p.value(), 1.0 - decay);
  }
  auto target_buffers = ema.named_buffers();
  for (const auto& b : model.named_buffers()) target_buffers[b.key()].copy_(b.value());
}

}  // namespace smd
