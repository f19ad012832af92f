// A front kick: weight onto the support leg, the kicking leg chambers (hip back, knee
// bent), snaps forward (hip flexed, knee extended), recoils and returns to its footprint.
// The kicking leg blends from its IK stance solution to keyed angles and back.
#include <algorithm>
#include <cmath>

#include "core/motion/internal/arm_keys.h"
#include "core/motion/internal/curves.h"
#include "core/motion/internal/pose_track.h"
#include "core/motion/internal/stance.h"

namespace smd {
namespace motion_internal {

PoseTrack GenerateKick(const GeneratorInput& in) {
  const Subject& s = *in.subject;
  const MotionVariation& v = in.variation;
  const int leg = v.side == Side::kLeft ? 0 : 1;
  const float side = leg == 0 ? 1.0f : -1.0f;
  const float pace = std::clamp(v.speed * s.mass_factor, 0.6f, 1.4f);
  // Each kick takes at least 1.5 s: the snap from chamber to full height lasts 18% of
  // it, and three kicks squeezed into 3.6 s (1.2 s each) swung the kicking hip by 0.63
  // rad per frame. Only as many kicks as fit are done (at least one), and the captions
  // count those (track.repetitions).
  constexpr float kMinKickSeconds = 1.5f;
  const int reps = std::max(
      1, std::min(v.repetitions, static_cast<int>((in.duration() - 0.4f) / kMinKickSeconds)));
  const float per = std::min((in.duration() - 0.4f) / reps, std::max(kMinKickSeconds, 2.0f / pace));
  const float lead = std::max(0.2f, 0.5f * (in.duration() - reps * per));
  const float height = std::clamp(1.2f * v.amplitude * s.mass_factor, 0.6f, 1.7f);  // hip flexion
  // Keyed kicking-leg angles (hip flexion as "forward", knee as "elbow") and a blend
  // weight from the IK stance to them.
  ArmKeys leg_keys, arm_keys;
  const ArmAngles rest{0, 0, 0, 0.05f, 0, 0};
  for (int r = 0; r < reps; ++r) {
    const float t0 = lead + r * per;
    leg_keys.Add(t0, rest);
    arm_keys.Add(t0, {0, 0, 0, 0.15f, 0, 0});
    leg_keys.Add(t0 + 0.3f * per, {-0.3f, 0, 0, 1.4f, 0, 0});
    arm_keys.Add(t0 + 0.3f * per, {0.3f, 0.3f, 0, 0.6f, 0, 0});
    leg_keys.Add(t0 + 0.48f * per, {height, 0, 0, 0.15f, 0, 0});
    arm_keys.Add(t0 + 0.48f * per, {-0.5f, 0.5f, 0, 0.5f, 0, 0.2f});
    leg_keys.Add(t0 + 0.65f * per, {0.5f * height, 0, 0, 1.1f, 0, 0});
    leg_keys.Add(t0 + 0.9f * per, rest);
    arm_keys.Add(t0 + 0.9f * per, {0, 0, 0, 0.15f, 0, 0});
  }
  const float yaw = v.initial_heading;
  const FramePose standing = StandingPose(s);
  const StanceFeet feet = MakeStanceFeet(s, Eigen::Vector3f::Zero(), yaw, 0.03f);
  const Eigen::Vector3f lateral = RotY(yaw) * Eigen::Vector3f::UnitX();

  PoseTrack track;
  track.repetitions = reps;
  track.frames.resize(in.frames);
  track.grounded.assign(in.frames, 1);
  for (int f = 0; f < in.frames; ++f) {
    const float t = in.time(f);
    const int r = std::clamp(static_cast<int>((t - lead) / per), 0, reps - 1);
    const float t0 = lead + r * per;
    // Weight on the support leg for the whole kick.
    const float weight = Window(t0, t0 + per, 0.25f * per, t);
    const float blend = Window(t0 + 0.1f * per, t0 + 0.95f * per, 0.15f * per, t);
    const ArmAngles k = leg_keys.At(t);
    const ArmAngles a = arm_keys.At(t);
    FramePose pose = standing;
    pose.local[kPelvis] = RotY(yaw) * RotX(-0.12f * std::max(0.0f, k.forward) / height);
    pose.pelvis = Eigen::Vector3f(0, standing.pelvis.y() - 0.015f, 0) -
                  side * lateral * (0.07f * weight) -
                  HeadingDirection(yaw) * (0.03f * std::max(0.0f, k.forward) / height);
    PlantFeet(s, feet, &pose);
    const int hip = kLHip + leg, knee = kLKnee + leg, ankle = kLAnkle + leg;
    const Eigen::Quaternionf keyed_hip = pose.local[kPelvis].conjugate() * RotY(yaw) *
                                         RotX(-k.forward);
    pose.local[hip] = pose.local[hip].slerp(blend, keyed_hip);
    pose.local[knee] = pose.local[knee].slerp(blend, RotX(k.elbow));
    pose.local[ankle] = pose.local[ankle].slerp(blend, RotX(0.35f * blend));
    // The arm opposite the kicking leg swings forward, the other back, for balance.
    SetArm(1 - leg, a.forward, a.raise, 0, a.elbow, &pose);
    SetArm(leg, -0.6f * a.forward, a.raise, 0, a.elbow, &pose);
    pose.local[kSpine2] = RotX(a.trunk_flex);
    track.frames[f] = pose;
  }
  return track;
}

}  // namespace motion_internal
}  // namespace smd
