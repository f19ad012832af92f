// Resampling a MotionClip to another frame rate: translations linearly, rotations by
// quaternion slerp per joint. Private to core/data.
#ifndef SMD_CORE_DATA_INTERNAL_CLIP_RESAMPLING_H_
#define SMD_CORE_DATA_INTERNAL_CLIP_RESAMPLING_H_

#include "core/motion/motion_clip.h"

namespace smd {
namespace data_internal {

// The clip at `fps` over the same duration (frame k at time k / fps, the last frame at or
// before the last source frame's time). REQUIRES: fps > 0, clip.fps > 0, at least one
// frame, rotations in 3-column groups.
MotionClip ResampleClip(const MotionClip& clip, double fps);

}  // namespace data_internal
}  // namespace smd

#endif  // SMD_CORE_DATA_INTERNAL_CLIP_RESAMPLING_H_
