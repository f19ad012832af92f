// The one place where LibTorch's exceptions become absl::Status values.
//
//   absl::Status s = TorchCall("spectral forward", [&] { out = torch::matmul(a, b); });
//
// LibTorch reports shape, dtype and device errors by throwing c10::Error; smd's public
// APIs return Status instead, so every call into LibTorch that can fail on user input is
// wrapped at the API boundary.
#ifndef SMD_CORE_UTIL_TORCH_STATUS_H_
#define SMD_CORE_UTIL_TORCH_STATUS_H_

#include <exception>
#include <functional>
#include "absl/strings/string_view.h"

#include "absl/status/status.h"

namespace smd {

// Converts an exception (c10::Error or any std::exception) to INTERNAL or
// INVALID_ARGUMENT, prefixed with `context`; LibTorch's C++ backtrace is dropped.
absl::Status StatusFromException(const std::exception& e, absl::string_view context);

// Runs `fn`, returning OK or the Status of whatever it threw.
absl::Status TorchCall(absl::string_view context, const std::function<void()>& fn);

}  // namespace smd

#endif  // SMD_CORE_UTIL_TORCH_STATUS_H_
