// Classifier-free guidance with two conditions (paper Eq. 15):
//
//   x0 = u + s_d (d - u) + s_s (s - u) = (1 - s_d - s_s) u + s_d d + s_s s
//
// where u is the prediction with both conditions masked, d with the dynamic condition
// (text or action) only, s with the shape condition only. The guided prediction is a
// weighted sum of up to three model rows; rows whose weight is 0 are never computed, so
// (s_d, s_s) = (1, 0) costs one row and (0.85, 0.7) three.
#ifndef SMD_CORE_DIFFUSION_GUIDANCE_H_
#define SMD_CORE_DIFFUSION_GUIDANCE_H_

#include <vector>

#include <ATen/core/Tensor.h>

#include "absl/status/status.h"

namespace smd {

struct GuidanceScales {
  float dynamic = 0.85f;  // s_d (Table 1)
  float shape = 0.7f;     // s_s
};

// Which conditions one model row sees.
struct GuidanceRow {
  bool dynamic = false;  // false: the dynamic condition is replaced by its null embedding
  bool shape = false;
  float weight = 0;
};

// The rows Eq. 15 needs for these scales, nonzero weights only, in the order u, d, s.
std::vector<GuidanceRow> GuidanceRows(const GuidanceScales& scales);

// sum_r rows[r].weight * predictions[r]; predictions [R, ...] stacked in `rows` order.
at::Tensor CombineGuidance(const std::vector<GuidanceRow>& rows, const at::Tensor& predictions);

// INVALID_ARGUMENT naming the field if a scale is not finite or outside [0, 10].
absl::Status ValidateGuidance(const GuidanceScales& scales);

}  // namespace smd

#endif  // SMD_CORE_DIFFUSION_GUIDANCE_H_
