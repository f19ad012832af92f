// Exponential moving average of a module's weights: after each optimiser step,
// ema = decay * ema + (1 - decay) * weights. Diffusion models sample much better from the
// averaged weights than from the last step's; the bundle keeps only these.
#ifndef SMD_CORE_TRAIN_EMA_H_
#define SMD_CORE_TRAIN_EMA_H_

#include <torch/torch.h>

namespace smd {

// REQUIRES: `ema` and `model` have the same architecture (same parameter and buffer names).
void CopyWeights(torch::nn::Module& ema, const torch::nn::Module& model);
void UpdateEma(torch::nn::Module& ema, const torch::nn::Module& model, double decay);

}  // namespace smd

#endif  // SMD_CORE_TRAIN_EMA_H_
