#include "server/denoiser.h"

#include "core/util/status_macros.h"
#include "core/util/torch_status.h"

namespace smd::server {

absl::StatusOr<std::vector<torch::Tensor>> BundleDenoiser::Predict(const std::vector<DenoiseItem>& items) {
  return GuidedPredictions(*bundle_, items);
}

absl::StatusOr<torch::Tensor> BundleDenoiser::Decode(const torch::Tensor& x_n) {
  SMD_ASSIGN_OR_RETURN(torch::Tensor x0, DecodeSample(*bundle_, x_n));
  torch::Tensor cpu;
  SMD_RETURN_IF_ERROR(TorchCall("copying the motion to the CPU", [&] { cpu = x0.to(torch::kCPU); }));
  return cpu;
}

}  // namespace smd::server
