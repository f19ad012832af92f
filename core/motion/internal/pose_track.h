// A generated motion before posing: per-frame skeleton poses and which frames are meant
// to have the body on the ground. Private to core/motion.
#ifndef SMD_CORE_MOTION_INTERNAL_POSE_TRACK_H_
#define SMD_CORE_MOTION_INTERNAL_POSE_TRACK_H_

#include <cstdint>
#include <vector>

#include "core/motion/internal/subject.h"
#include "core/motion/procedural_motion.h"

namespace smd {
namespace motion_internal {

struct PoseTrack {
  std::vector<FramePose> frames;
  // 1 where the lowest vertex should touch the ground (a foot, knee or hand in contact),
  // 0 in flight; grounding interpolates the vertical correction across flights.
  std::vector<uint8_t> grounded;
  // Repetitions actually performed, where the generator fits fewer than the variation
  // asks for into the clip (0: as asked, or not a repeated action). Captions describe
  // this count, not the requested one.
  int repetitions = 0;
  // Relative pace (MotionVariation::speed) actually used, where a walk or run goes
  // slower than the variation asks for (tight turns); 0: as asked. Captions describe it.
  float speed = 0;
};

// What every action generator receives. `frames` >= 1, fps > 0.
struct GeneratorInput {
  const Subject* subject;
  MotionVariation variation;
  int frames;
  float fps;
  float duration() const { return frames / fps; }
  float time(int f) const { return f / fps; }
};

// One generator per action, each in its own file under internal/.
PoseTrack GenerateLocomotion(const GeneratorInput& in, bool run);   // gait.cc
PoseTrack GenerateJump(const GeneratorInput& in);                   // jump.cc
PoseTrack GenerateJumpingJacks(const GeneratorInput& in);           // jumping_jacks.cc
PoseTrack GenerateSit(const GeneratorInput& in);                    // sit.cc
PoseTrack GenerateStretch(const GeneratorInput& in);                // stretch.cc
PoseTrack GenerateThrow(const GeneratorInput& in);                  // throw.cc
PoseTrack GenerateKick(const GeneratorInput& in);                   // kick.cc
PoseTrack GenerateWave(const GeneratorInput& in);                   // wave.cc
PoseTrack GenerateCrawl(const GeneratorInput& in);                  // crawl.cc

}  // namespace motion_internal
}  // namespace smd

#endif  // SMD_CORE_MOTION_INTERNAL_POSE_TRACK_H_
