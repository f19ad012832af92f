// Waving: one arm (or both) rises out to the side with the forearm up, the hand sweeps
// side to side a few times, the arm comes down.
#include <algorithm>
#include <cmath>

#include "core/motion/internal/curves.h"
#include "core/motion/internal/pose_track.h"
#include "core/motion/internal/stance.h"

namespace smd {
namespace motion_internal {

PoseTrack GenerateWave(const GeneratorInput& in) {
  const Subject& s = *in.subject;
  const MotionVariation& v = in.variation;
  const int arm = v.side == Side::kLeft ? 0 : 1;
  const float pace = std::clamp(v.speed, 0.6f, 1.4f);
  const float wave_hz = 1.8f * pace * std::sqrt(s.mass_factor);  // sweeps per second
  const float t_raise = 0.6f / pace;
  const int reps = std::max(1, std::min(v.repetitions,
                                        static_cast<int>((in.duration() - 2 * t_raise - 0.3f) * wave_hz)));
  const float t_wave = reps / wave_hz;
  const float start = std::max(0.1f, 0.5f * (in.duration() - t_wave - 2 * t_raise));
  const float wave_start = start + t_raise, wave_end = wave_start + t_wave;
  const float sweep = 0.3f * v.amplitude;
  const float yaw = v.initial_heading;
  const FramePose standing = StandingPose(s);
  const StanceFeet feet = MakeStanceFeet(s, Eigen::Vector3f::Zero(), yaw, 0.04f);

  PoseTrack track;
  track.repetitions = reps;  // may be fewer than asked: captions count these
  track.frames.resize(in.frames);
  track.grounded.assign(in.frames, 1);
  for (int f = 0; f < in.frames; ++f) {
    const float t = in.time(f);
    const float up = Window(start, wave_end + t_raise, t_raise, t);
    // The sweep fades in and out with the arm so that it starts and stops smoothly.
    const float osc = std::sin(2 * kPi * wave_hz * (t - wave_start)) *
                      Window(wave_start - 0.2f, wave_end + 0.2f, 0.25f, t);
    FramePose pose = standing;
    pose.local[kPelvis] = RotY(yaw);
    pose.pelvis = Eigen::Vector3f(0, standing.pelvis.y() - 0.005f, 0);
    PlantFeet(s, feet, &pose);
    for (int k = 0; k < 2; ++k) {
      if (k != arm && !v.both_sides) continue;
      SetArm(k, 0.2f * up, (1.6f + 0.4f * v.amplitude) * up + sweep * osc * up, -1.5f * up,
             0.15f + 1.25f * up, &pose);
      const float wrist_side = k == 0 ? 1.0f : -1.0f;
      pose.local[kLWrist + k] = RotZ(wrist_side * 0.4f * osc * up);
    }
    pose.local[kHead] = RotY((arm == 0 ? 0.15f : -0.15f) * up * !v.both_sides);
    track.frames[f] = pose;
  }
  return track;
}

}  // namespace motion_internal
}  // namespace smd
