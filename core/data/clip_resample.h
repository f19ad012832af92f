// Resampling a MotionClip to another frame rate, for sources whose clips are not at the
// dataset's fps (AMASS at 60-120 fps, BVH at 120 fps).
//
//   SMD_ASSIGN_OR_RETURN(MotionClip c20, ResampleClip(clip, /*fps=*/20));
#ifndef SMD_CORE_DATA_CLIP_RESAMPLE_H_
#define SMD_CORE_DATA_CLIP_RESAMPLE_H_

#include "absl/status/statusor.h"
#include "core/motion/motion_clip.h"

namespace smd {

// `clip` at `fps`: frame i is at time i / fps, for every such time within the clip's
// duration [0, (F - 1) / clip.fps]; translations are interpolated linearly and every
// joint's rotation by quaternion slerp (shortest arc). The clip is returned unchanged when
// its fps is already `fps` (within 1e-9). INVALID_ARGUMENT if fps <= 0 or the clip fails
// ValidateMotionClip.
absl::StatusOr<MotionClip> ResampleClip(const MotionClip& clip, double fps);

}  // namespace smd

#endif  // SMD_CORE_DATA_CLIP_RESAMPLE_H_
