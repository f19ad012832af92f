// Tensors and module weights as named arrays (core/util/npz.h's NpzArrays), the contents of
// the model files (core/util/array_file.h, core/model/model_bundle.h).
//
//   NpzArrays arrays;
//   PutModule(arrays, "stae/", *bundle.stae);          // "stae/encoder.0.weight", ...
//   arrays["basis"] = TensorToArray(bundle.basis);
//   ...
//   SMD_RETURN_IF_ERROR(TakeModule(arrays, "stae/", *stae, path));
//   SMD_ASSIGN_OR_RETURN(torch::Tensor basis, GetTensor(arrays, "basis", path));
#ifndef SMD_CORE_MODEL_MODULE_ARRAYS_H_
#define SMD_CORE_MODEL_MODULE_ARRAYS_H_

#include <string>

#include <torch/nn/module.h>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/util/npz.h"

namespace smd {

// The tensor's values, copied to the CPU in C order. REQUIRES: a float32, float64, int32,
// int64, uint8 or bool tensor.
NpyArray TensorToArray(const torch::Tensor& tensor);
// A CPU tensor holding the array's values. DATA_LOSS naming `source` for a dtype LibTorch
// has no tensor for (uint32, strings).
absl::StatusOr<torch::Tensor> ArrayToTensor(const NpyArray& array, const std::string& source);
// ArrayToTensor of arrays[key]; NOT_FOUND naming `source` and `key` if it is absent.
absl::StatusOr<torch::Tensor> GetTensor(const NpzArrays& arrays, const std::string& key,
                                        const std::string& source);

// Every parameter and buffer of `module` (its submodules' included) as arrays named
// `prefix` + the dotted name LibTorch gives it.
void PutModule(NpzArrays& arrays, const std::string& prefix, const torch::nn::Module& module);
// Copies the arrays under `prefix` into `module`'s parameters and buffers. DATA_LOSS naming
// `source` and the entry when one is missing, has another shape or dtype than the module
// (usually weights that do not fit the stored config), or is not one of the module's.
absl::Status TakeModule(const NpzArrays& arrays, const std::string& prefix,
                        torch::nn::Module& module, const std::string& source);

}  // namespace smd

#endif  // SMD_CORE_MODEL_MODULE_ARRAYS_H_
