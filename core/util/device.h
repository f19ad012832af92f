// The --device flag: "cpu", "cuda" or "cuda:N". smd never assumes a device; every model,
// tensor and trainer takes one.
#ifndef SMD_CORE_UTIL_DEVICE_H_
#define SMD_CORE_UTIL_DEVICE_H_

#include <c10/core/Device.h>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace smd {

// INVALID_ARGUMENT for other names; FAILED_PRECONDITION for CUDA when this build or
// machine has none (the message says which).
absl::StatusOr<c10::Device> ParseDevice(absl::string_view name);

}  // namespace smd

#endif  // SMD_CORE_UTIL_DEVICE_H_
