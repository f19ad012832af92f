#include "core/util/torch_status.h"

#include <c10/util/Exception.h>

#include "absl/strings/str_cat.h"

namespace smd {

absl::Status StatusFromException(const std::exception& e, absl::string_view context) {
  if (const auto* c10_error = dynamic_cast<const c10::Error*>(&e)) {
    // Shape/dtype/device mismatches surface as c10::Error: the caller passed bad tensors.
    return absl::InvalidArgumentError(
        absl::StrCat(context, ": ", c10_error->what_without_backtrace()));
  }
  return absl::InternalError(absl::StrCat(context, ": ", e.what()));
}

absl::Status TorchCall(absl::string_view context, const std::function<void()>& fn) {
  try {
    fn();
  } catch (const std::exception& e) {
    return StatusFromException(e, context);
  }
  return absl::OkStatus();
}

}  // namespace smd
