// An overhand throw with one arm: wind-up (arm cocked back, trunk turned away), release
// (trunk unwinds, arm whips forward over the shoulder), follow-through, recovery.
#include <algorithm>
#include <cmath>

#include "core/motion/internal/arm_keys.h"
#include "core/motion/internal/curves.h"
#include "core/motion/internal/pose_track.h"
#include "core/motion/internal/stance.h"

namespace smd {
namespace motion_internal {

PoseTrack GenerateThrow(const GeneratorInput& in) {
  const Subject& s = *in.subject;
  const MotionVariation& v = in.variation;
  const int arm = v.side == Side::kLeft ? 0 : 1;
  const float turn_sign = arm == 0 ? 1.0f : -1.0f;  // wind-up turns towards the arm's side
  const int reps = std::max(1, v.repetitions);
  const float pace = std::clamp(v.speed * s.mass_factor, 0.6f, 1.4f);
  const float amp = v.amplitude * s.mass_factor;
  const float per = std::min((in.duration() - 0.4f) / reps, 2.6f / pace);
  const float lead = std::max(0.2f, 0.5f * (in.duration() - reps * per));
  ArmKeys throwing, other;
  for (int r = 0; r < reps; ++r) {
    const float t0 = lead + r * per;
    const ArmAngles rest{0, 0, 0, 0.15f, 0, 0};
    throwing.Add(t0, rest);
    other.Add(t0, rest);
    // Cocked: upper arm out to the side and back, forearm up.
    throwing.Add(t0 + 0.35f * per, {-0.5f * amp, 1.35f, -1.4f, 1.6f, 0.45f * amp * turn_sign, -0.05f});
    other.Add(t0 + 0.35f * per, {0.9f * amp, 0.6f, 0, 0.3f, 0, 0});
    throwing.Add(t0 + 0.5f * per, {0.9f * amp, 1.7f, -0.6f, 0.4f, -0.35f * amp * turn_sign, 0.2f});
    other.Add(t0 + 0.5f * per, {0.2f, 0.2f, 0, 0.8f, 0, 0});
    throwing.Add(t0 + 0.65f * per, {1.1f * amp, 0.4f, 0.0f, 0.3f, -0.4f * amp * turn_sign, 0.35f * amp});
    other.Add(t0 + 0.65f * per, {-0.2f, 0.1f, 0, 0.6f, 0, 0});
    throwing.Add(t0 + per, rest);
    other.Add(t0 + per, rest);
  }
  const float yaw = v.initial_heading;
  const FramePose standing = StandingPose(s);
  // The foot opposite the throwing arm stands 20 cm forward.
  const float stagger = 0.2f * (s.leg_length / kReferenceLegLength);
  StanceFeet feet = MakeStanceFeet(s, Eigen::Vector3f::Zero(), yaw, 0.06f, 0.0f);
  feet.ankle[1 - arm] += HeadingDirection(yaw) * stagger;

  PoseTrack track;
  track.frames.resize(in.frames);
  track.grounded.assign(in.frames, 1);
  for (int f = 0; f < in.frames; ++f) {
    const float t = in.time(f);
    const ArmAngles a = throwing.At(t);
    const ArmAngles b = other.At(t);
    FramePose pose = standing;
    pose.local[kPelvis] = RotY(yaw + 0.4f * a.trunk_yaw) * RotX(0.5f * a.trunk_flex);
    for (int j : {kSpine1, kSpine2, kSpine3}) {
      pose.local[j] = RotY(0.2f * a.trunk_yaw) * RotX(0.2f * a.trunk_flex);
    }
    pose.local[kNeck] = RotY(-0.6f * a.trunk_yaw) * RotX(-0.5f * a.trunk_flex);
    // Weight moves from the back foot to the front one through the throw.
    const float shift = stagger * (0.3f + 0.4f * std::clamp(a.trunk_flex / 0.35f, -0.5f, 1.0f));
    pose.pelvis = Eigen::Vector3f(0, standing.pelvis.y() - 0.02f, 0) +
                  HeadingDirection(yaw) * shift;
    PlantFeet(s, feet, &pose);
    SetArm(arm, a.forward, a.raise, a.twist, a.elbow, &pose);
    SetArm(1 - arm, b.forward, b.raise, b.twist, b.elbow, &pose);
    track.frames[f] = pose;
  }
  return track;
}

}  // namespace motion_internal
}  // namespace smd
