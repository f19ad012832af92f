// Fuzzes the BVH parser (core/motion/bvh.h) and what the dataset importers do next with a
// parsed clip (core/data/file_sources.cc: drop the T-pose frame, resample to the dataset's
// fps, forward kinematics): any text either fails with a Status or gives a clip whose
// channels index its value matrix and which those steps handle.
#include <cmath>
#include <cstdint>

#include "core/motion/bvh.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  absl::StatusOr<smd::BvhMotion> clip = smd::ParseBvh(smd::fuzz::AsText(data, size), "fuzz.bvh");
  if (!clip.ok()) return 0;
  int channels = 0;
  for (size_t i = 0; i < clip->joints.size(); ++i) {
    const smd::BvhJoint& j = clip->joints[i];
    SMD_FUZZ_CHECK(j.parent < static_cast<int>(i), "parents come before children");
    SMD_FUZZ_CHECK(i == 0 || j.parent >= 0, "one root");
    SMD_FUZZ_CHECK(j.first_channel == channels, "channels are consecutive");
    channels += static_cast<int>(j.channels.size());
  }
  SMD_FUZZ_CHECK(channels == clip->values.cols(), "one value column per channel");
  SMD_FUZZ_CHECK(clip->frame_time > 0 && std::isfinite(clip->frame_time), "frame time");
  if (clip->num_frames() == 0) return 0;
  smd::BvhMotion motion = *clip;
  if (motion.num_frames() > 1) motion = smd::DropFirstFrames(motion, 1);
  motion = smd::ResampleBvh(motion, /*fps=*/20.0);
  SMD_FUZZ_CHECK(motion.num_frames() >= 1, "resampling keeps a frame");
  // Positions may overflow to infinity for absurd (finite) offsets; only memory safety
  // and UB are checked here.
  for (int f : {0, motion.num_frames() - 1}) {
    SMD_FUZZ_CHECK(smd::BvhGlobalPositions(motion, f).size() == motion.joints.size(), "FK");
  }
  return 0;
}
