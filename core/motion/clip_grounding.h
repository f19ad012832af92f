// Putting a motion clip's feet on the ground plane y = 0: per-frame lowest vertex of the
// posed body, and a constant vertical shift of the root translation.
//
//   SMD_ASSIGN_OR_RETURN(BodyModelTensors tensors, BodyModelTensors::Create(body, torch::kCPU));
//   SMD_ASSIGN_OR_RETURN(float shift, GroundClip(tensors, /*percentile=*/0.2, &clip));
//
// A constant shift (not per frame) keeps jumps in the air and the vertical motion of the
// root as it was captured.
#ifndef SMD_CORE_MOTION_CLIP_GROUNDING_H_
#define SMD_CORE_MOTION_CLIP_GROUNDING_H_

#include <vector>

#include "absl/status/statusor.h"
#include "core/body/body_forward.h"
#include "core/motion/motion_clip.h"

namespace smd {

// [F] the lowest y (metres) of the posed mesh in each frame of `clip` on `body` (clip.shape
// as the shape), posed in batches of `batch_frames` frames. INVALID_ARGUMENT if the clip
// fails ValidateMotionClip for the body's joint count or `body` is not float32 on the CPU.
absl::StatusOr<std::vector<float>> LowestVertexPerFrame(const BodyModelTensors& body,
                                                        const MotionClip& clip,
                                                        int batch_frames = 64);

// The `percentile` (in [0, 1]) of values, by linear interpolation between order
// statistics. REQUIRES: values is not empty.
float Percentile(std::vector<float> values, double percentile);

// Shifts clip->root_translation's y so that the `percentile` of the per-frame lowest
// vertex lies at y = 0 and returns the shift subtracted (metres). A low percentile rather
// than the median, because jumps spend many frames in the air; not the minimum, so that
// one frame of foot penetration does not lift the whole clip. Errors as
// LowestVertexPerFrame; clip is unchanged on failure.
absl::StatusOr<float> GroundClip(const BodyModelTensors& body, double percentile,
                                 MotionClip* clip);

}  // namespace smd

#endif  // SMD_CORE_MOTION_CLIP_GROUNDING_H_
