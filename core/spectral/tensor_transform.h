// The graph Fourier transform on torch tensors, on whatever device they live (CPU or
// CUDA): the form the model, the trainer and the server use.
//
//   SMD_ASSIGN_OR_RETURN(torch::Tensor u, BasisTensor(basis, torch::kCUDA));  // [N, k]
//   SMD_ASSIGN_OR_RETURN(torch::Tensor c, SpectralForwardTensor(u, verts));   // [F, k, 3]
//   SMD_ASSIGN_OR_RETURN(torch::Tensor v, SpectralInverseTensor(u, c));       // [F, N, 3]
//
// Only ATen's Tensor header is included here, not <torch/torch.h>: this header is meant
// to be cheap to include.
#ifndef SMD_CORE_SPECTRAL_TENSOR_TRANSFORM_H_
#define SMD_CORE_SPECTRAL_TENSOR_TRANSFORM_H_

#include <ATen/core/Tensor.h>
#include <c10/core/Device.h>

#include "absl/status/statusor.h"
#include "core/spectral/spectral_basis.h"

namespace smd {

// The first `k` eigenvectors (all if k <= 0) as a [N, k] float32 tensor on `device`.
// INVALID_ARGUMENT if k > basis.k().
absl::StatusOr<at::Tensor> BasisTensor(const SpectralBasis& basis, const c10::Device& device,
                                       int k = 0);

// basis: [N, k] float32; vertices: [..., N, 3] float32 on the same device -> [..., k, 3].
absl::StatusOr<at::Tensor> SpectralForwardTensor(const at::Tensor& basis,
                                                 const at::Tensor& vertices);

// basis: [N, k]; coefficients: [..., k', 3] with k' <= k (the first k' eigenvectors are
// used) -> [..., N, 3].
absl::StatusOr<at::Tensor> SpectralInverseTensor(const at::Tensor& basis,
                                                 const at::Tensor& coefficients);

}  // namespace smd

#endif  // SMD_CORE_SPECTRAL_TENSOR_TRANSFORM_H_
