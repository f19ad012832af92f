// Posing a whole clip at once (one batched forward pass over its frames, CPU) and
// grounding it: the vertical correction that puts the lowest vertex on y = 0 in frames
// where the body is on the ground. Used by the procedural generator and by tests.
//
//   SMD_ASSIGN_OR_RETURN(BodyModelTensors body, BodyModelTensors::Create(model, torch::kCPU));
//   SMD_ASSIGN_OR_RETURN(RowMatrixXf verts, PoseClipVertices(body, clip));  // [F, N * 3]
#ifndef SMD_CORE_MOTION_INTERNAL_CLIP_POSING_H_
#define SMD_CORE_MOTION_INTERNAL_CLIP_POSING_H_

#include <cstdint>
#include <vector>

#include "absl/status/statusor.h"
#include "core/body/body_forward.h"
#include "core/motion/motion_clip.h"

namespace smd {
namespace motion_internal {

// Vertices of every frame of `clip` posed on `body` with the clip's shape: [F, N * 3]
// row-major, metres. REQUIRES: body float32; the clip's joint count and shape length fit
// the body. INVALID_ARGUMENT otherwise.
absl::StatusOr<RowMatrixXf> PoseClipVertices(const BodyModelTensors& body,
                                             const MotionClip& clip);

// Lowest vertex height (metres) of every frame of `clip` on `body`.
absl::StatusOr<std::vector<float>> LowestVertexHeights(const BodyModelTensors& body,
                                                       const MotionClip& clip);

// Shifts clip->root_translation vertically: frames with grounded[f] != 0 by minus their
// lowest vertex height (so that vertex is at y = 0), the others by the correction
// linearly interpolated between the nearest grounded frames (held at the ends). With no
// grounded frame at all, the clip is left as it is. REQUIRES: grounded.size() == frames.
absl::Status GroundClip(const BodyModelTensors& body, const std::vector<uint8_t>& grounded,
                        MotionClip* clip);

}  // namespace motion_internal
}  // namespace smd

#endif  // SMD_CORE_MOTION_INTERNAL_CLIP_POSING_H_
