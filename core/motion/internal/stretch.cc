// An overhead stretch: both arms rise above the head, the body reaches up and bends to
// one side and the other, then the arms come down; repeated.
#include <algorithm>
#include <cmath>

#include "core/motion/internal/curves.h"
#include "core/motion/internal/pose_track.h"
#include "core/motion/internal/stance.h"

namespace smd {
namespace motion_internal {

PoseTrack GenerateStretch(const GeneratorInput& in) {
  const Subject& s = *in.subject;
  const MotionVariation& v = in.variation;
  const int reps = std::max(1, v.repetitions);
  const float lead = 0.3f;
  const float per = (in.duration() - 2 * lead) / reps;
  const float yaw = v.initial_heading;
  const float first_side = v.side == Side::kLeft ? 1.0f : -1.0f;  // +Z spine = bend right
  const float bend = 0.18f * v.amplitude * s.mass_factor;           // rad per spine joint
  const FramePose standing = StandingPose(s);
  const StanceFeet feet = MakeStanceFeet(s, Eigen::Vector3f::Zero(), yaw, 0.05f);

  PoseTrack track;
  track.frames.resize(in.frames);
  track.grounded.assign(in.frames, 1);
  for (int f = 0; f < in.frames; ++f) {
    const float t = in.time(f);
    const int r = std::clamp(static_cast<int>((t - lead) / per), 0, reps - 1);
    const float t0 = lead + r * per;
    const float u = (t - t0) / per;  // [0, 1] within this repetition
    // Arms up over the first 30%, down over the last 25%; side bends in between.
    const float up = Window(0.0f, 1.0f, 0.3f, u) * (t >= lead && t <= lead + reps * per);
    const float side = std::sin(2 * kPi * SmootherStep(0.3f, 0.75f, u));
    const float lateral = -first_side * bend * side * up;
    FramePose pose = standing;
    pose.local[kPelvis] = RotY(yaw);
    for (int j : {kSpine1, kSpine2, kSpine3}) pose.local[j] = RotZ(lateral) * RotX(-0.05f * up);
    pose.local[kNeck] = RotX(-0.25f * up);
    pose.pelvis = Eigen::Vector3f(0, standing.pelvis.y() - 0.005f, 0) +
                  RotY(yaw) * Eigen::Vector3f(-lateral * 0.2f, 0, 0);
    PlantFeet(s, feet, &pose);
    for (int k = 0; k < 2; ++k) SetArm(k, 0.15f * up, 2.6f * up, 0.0f, 0.15f, &pose);
    pose.local[kLCollar] = RotZ(0.25f * up);
    pose.local[kRCollar] = RotZ(-0.25f * up);
    track.frames[f] = pose;
  }
  return track;
}

}  // namespace motion_internal
}  // namespace smd
