#include "core/diffusion/guidance.h"

#include <cmath>

#include <torch/torch.h>

#include "absl/strings/str_cat.h"

namespace smd {

std::vector<GuidanceRow> GuidanceRows(const GuidanceScales& scales) {
  std::vector<GuidanceRow> rows;
  const float unconditional = 1.0f - scales.dynamic - scales.shape;
  if (unconditional != 0) rows.push_back({false, false, unconditional});
  if (scales.dynamic != 0) rows.push_back({true, false, scales.dynamic});
  if (scales.shape != 0) rows.push_back({false, true, scales.shape});
  return rows;
}

at::Tensor CombineGuidance(const std::vector<GuidanceRow>& rows, const at::Tensor& predictions) {
  at::Tensor out = rows[0].weight * predictions[0];
  for (size_t r = 1; r < rows.size(); ++r) out = out + rows[r].weight * predictions[r];
  return out;
}

absl::Status ValidateGuidance(const GuidanceScales& scales) {
  for (auto [name, value] : {std::pair<const char*, float>{"guidance_dynamic", scales.dynamic},
                             {"guidance_shape", scales.shape}}) {
    if (!std::isfinite(value) || value < 0 || value > 10) {
      return absl::InvalidArgumentError(
          absl::StrCat(name, ": must be a number in [0, 10], got ", value));
    }
  }
  return absl::OkStatus();
}

}  // namespace smd
