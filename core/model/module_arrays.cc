#include "core/model/module_arrays.h"

#include <cstring>
#include <vector>

#include <torch/torch.h>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "core/util/status_macros.h"

namespace smd {
namespace {

// The dtypes both sides have.
constexpr std::pair<torch::ScalarType, NpyDtype> kDtypes[] = {
    {torch::kFloat32, NpyDtype::kFloat32}, {torch::kFloat64, NpyDtype::kFloat64},
    {torch::kInt32, NpyDtype::kInt32},     {torch::kInt64, NpyDtype::kInt64},
    {torch::kUInt8, NpyDtype::kUInt8},     {torch::kBool, NpyDtype::kBool}};

bool ToNpy(torch::ScalarType type, NpyDtype* out) {
  for (const auto& [t, n] : kDtypes) {
    if (t == type) {
      *out = n;
      return true;
    }
  }
  return false;
}

bool ToTorch(NpyDtype type, torch::ScalarType* out) {
  for (const auto& [t, n] : kDtypes) {
    if (n == type) {
      *out = t;
      return true;
    }
  }
  return false;
}

std::string Describe(c10::IntArrayRef sizes, torch::ScalarType type) {
  return absl::StrCat("[", absl::StrJoin(sizes, ", "), "] ", c10::toString(type));
}

// The module's parameters and buffers by dotted name.
std::vector<std::pair<std::string, torch::Tensor>> NamedTensors(const torch::nn::Module& module) {
  std::vector<std::pair<std::string, torch::Tensor>> out;
  for (const auto& p : module.named_parameters(/*recurse=*/true)) out.emplace_back(p.key(), p.value());
  for (const auto& b : module.named_buffers(/*recurse=*/true)) out.emplace_back(b.key(), b.value());
  return out;
}

}  // namespace

NpyArray TensorToArray(const torch::Tensor& tensor) {
  NpyArray a;
  const bool known = ToNpy(tensor.scalar_type(), &a.dtype);
  TORCH_CHECK(known, "TensorToArray: no .npy dtype for ", tensor.scalar_type());
  const torch::Tensor t = tensor.detach().to(torch::kCPU).contiguous();
  a.shape.assign(t.sizes().begin(), t.sizes().end());
  a.data.assign(static_cast<const char*>(t.data_ptr()), t.numel() * t.element_size());
  return a;
}

absl::StatusOr<torch::Tensor> ArrayToTensor(const NpyArray& array, const std::string& source) {
  torch::ScalarType type;
  if (!ToTorch(array.dtype, &type)) {
    return absl::DataLossError(absl::StrCat(source, ": dtype ", NpyDescr(array.dtype),
                                            " is not one a model's tensors have"));
  }
  torch::Tensor t = torch::empty(array.shape, torch::TensorOptions().dtype(type));
  if (!array.data.empty()) std::memcpy(t.data_ptr(), array.data.data(), array.data.size());
  return t;
}

absl::StatusOr<torch::Tensor> GetTensor(const NpzArrays& arrays, const std::string& key,
                                        const std::string& source) {
  auto it = arrays.find(key);
  if (it == arrays.end()) {
    return absl::NotFoundError(absl::StrCat(source, ": entry \"", key, "\" is missing"));
  }
  return ArrayToTensor(it->second, absl::StrCat(source, ": entry \"", key, "\""));
}

void PutModule(NpzArrays& arrays, const std::string& prefix, const torch::nn::Module& module) {
  for (const auto& [name, tensor] : NamedTensors(module)) arrays[prefix + name] = TensorToArray(tensor);
}

absl::Status TakeModule(const NpzArrays& arrays, const std::string& prefix,
                        torch::nn::Module& module, const std::string& source) {
  const auto named = NamedTensors(module);
  for (const auto& [name, target] : named) {
    const std::string key = prefix + name;
    auto it = arrays.find(key);
    if (it == arrays.end()) {
      return absl::DataLossError(absl::StrCat(source, ": the weights \"", key, "\" are missing"));
    }
    SMD_ASSIGN_OR_RETURN(torch::Tensor value, ArrayToTensor(it->second, absl::StrCat(source, ": \"", key, "\"")));
    if (!value.sizes().equals(target.sizes()) || value.scalar_type() != target.scalar_type()) {
      return absl::DataLossError(absl::StrCat(
          source, ": the weights \"", key, "\" are ", Describe(value.sizes(), value.scalar_type()),
          " but the stored config makes them ", Describe(target.sizes(), target.scalar_type())));
    }
    torch::NoGradGuard no_grad;
    target.copy_(value);
  }
  // Weights the module does not have mean that the file and its config disagree.
  for (auto it = arrays.lower_bound(prefix); it != arrays.end() && absl::StartsWith(it->first, prefix); ++it) {
    const std::string name = it->first.substr(prefix.size());
    bool known = false;
    for (const auto& n : named) known = known || n.first == name;
    if (!known) {
      return absl::DataLossError(absl::StrCat(source, ": the weights \"", it->first,
                                              "\" belong to no part of the stored config's model"));
    }
  }
  return absl::OkStatus();
}

}  // namespace smd
