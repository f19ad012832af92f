#include "core/spectral/tensor_transform.h"

#include <torch/torch.h>

#include "absl/strings/str_cat.h"
#include "core/util/torch_status.h"

namespace smd {
namespace {

absl::Status CheckBasis(const at::Tensor& basis) {
  if (!basis.defined() || basis.dim() != 2) {
    return absl::InvalidArgumentError("spectral transform: basis must be a [N, k] tensor");
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<at::Tensor> BasisTensor(const SpectralBasis& basis, const c10::Device& device,
                                       int k) {
  if (k <= 0) k = basis.k();
  if (k > basis.k()) {
    return absl::InvalidArgumentError(
        absl::StrCat("basis tensor: k = ", k, " but the basis has ", basis.k(), " vectors"));
  }
  at::Tensor out;
  absl::Status s = TorchCall("basis tensor", [&] {
    // Eigen stores [N, k] column-major: as row-major memory that is [k, N], i.e. U^T.
    const at::Tensor transposed = torch::from_blob(
        const_cast<float*>(basis.vectors.data()), {basis.k(), basis.num_vertices},
        torch::TensorOptions().dtype(torch::kFloat32));
    out = transposed.narrow(0, 0, k).t().contiguous().to(device);
  });
  if (!s.ok()) return s;
  return out;
}

absl::StatusOr<at::Tensor> SpectralForwardTensor(const at::Tensor& basis,
                                                 const at::Tensor& vertices) {
  if (absl::Status s = CheckBasis(basis); !s.ok()) return s;
  if (vertices.dim() < 2 || vertices.size(-1) != 3 || vertices.size(-2) != basis.size(0)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "spectral forward: vertices must be [..., N = ", basis.size(0), ", 3], got ",
        c10::str(vertices.sizes())));
  }
  at::Tensor out;
  absl::Status s = TorchCall("spectral forward", [&] { out = torch::matmul(basis.t(), vertices); });
  if (!s.ok()) return s;
  return out;
}

absl::StatusOr<at::Tensor> SpectralInverseTensor(const at::Tensor& basis,
                                                 const at::Tensor& coefficients) {
  if (absl::Status s = CheckBasis(basis); !s.ok()) return s;
  if (coefficients.dim() < 2 || coefficients.size(-1) != 3 ||
      coefficients.size(-2) > basis.size(1)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "spectral inverse: coefficients must be [..., k' <= ", basis.size(1), ", 3], got ",
        c10::str(coefficients.sizes())));
  }
  at::Tensor out;
  absl::Status s = TorchCall("spectral inverse", [&] {
    out = torch::matmul(basis.narrow(1, 0, coefficients.size(-2)), coefficients);
  });
  if (!s.ok()) return s;
  return out;
}

}  // namespace smd
