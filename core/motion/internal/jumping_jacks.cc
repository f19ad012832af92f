// Jumping jacks: small hops alternating feet apart with arms overhead and feet together
// with arms down. Pace and hop height follow the body's size and mass.
#include <algorithm>
#include <cmath>

#include "core/motion/internal/curves.h"
#include "core/motion/internal/pose_track.h"
#include "core/motion/internal/stance.h"

namespace smd {
namespace motion_internal {

PoseTrack GenerateJumpingJacks(const GeneratorInput& in) {
  const Subject& s = *in.subject;
  const MotionVariation& v = in.variation;
  const float scale = s.leg_length / kReferenceLegLength;
  // A full jack (out and back) takes ~1 s for the reference adult, scaling like a
  // pendulum (sqrt of leg length) and slower for heavier bodies.
  const float period = std::clamp(1.0f * std::sqrt(scale) / (v.speed * s.mass_factor), 0.7f, 1.6f);
  const float t_ground = 0.3f * period, t_flight = 0.2f * period;
  const int reps = std::max(1, std::min(v.repetitions,
                                        static_cast<int>((in.duration() - 0.4f) / period)));
  const float lead = std::max(0.2f, 0.5f * (in.duration() - reps * period - t_ground));
  const float spread = 0.2f * scale * v.amplitude * s.mass_factor;  // m per foot, outwards
  const float yaw = v.initial_heading;

  const FramePose standing = StandingPose(s);
  const float y_together = standing.pelvis.y() - 0.01f;
  const StanceFeet apart_feet = MakeStanceFeet(s, Eigen::Vector3f::Zero(), yaw, spread);
  const float y_apart = std::min(
      y_together, ReachableHeight(s, kLHip, Eigen::Vector3f::Zero(), RotY(yaw),
                                  apart_feet.ankle[0], 0.97f));
  // Ground phases alternate together (even) / apart (odd); flights are parabolas between
  // their heights, so the Hermite knots carry the ballistic velocities.
  const int phases = 2 * reps + 1;
  KnotCurve height, openness;
  std::vector<float> flight_start;
  float t = lead;
  height.Add(0, y_together);
  openness.Add(0, 0);
  float v_in = 0;
  for (int p = 0; p < phases; ++p) {
    const bool apart = p % 2 == 1;
    const float y = apart ? y_apart : y_together;
    const float dip = 0.03f * scale;
    height.Add(t, y, v_in);
    openness.Add(t, apart ? 1.0f : 0.0f);
    if (p + 1 == phases) {
      height.Add(t + t_ground, y, 0);
      break;
    }
    const float y_next = apart ? y_together : y_apart;
    const float v_up = (y_next - y) / t_flight + 0.5f * kGravity * t_flight;
    height.Add(t + 0.5f * t_ground, y - dip, 0);
    height.Add(t + t_ground, y, v_up);
    openness.Add(t + t_ground, apart ? 1.0f : 0.0f);
    flight_start.push_back(t + t_ground);
    v_in = v_up - kGravity * t_flight;
    t += t_ground + t_flight;
  }

  PoseTrack track;
  track.frames.resize(in.frames);
  track.grounded.assign(in.frames, 1);
  for (int f = 0; f < in.frames; ++f) {
    const float tf = in.time(f);
    FramePose pose = standing;
    pose.local[kPelvis] = RotY(yaw);
    const float open = openness.At(tf);
    pose.pelvis = Eigen::Vector3f(0, height.At(tf), 0);
    StanceFeet feet = MakeStanceFeet(s, Eigen::Vector3f::Zero(), yaw, spread * open);
    for (float t0 : flight_start) {
      if (tf > t0 && tf < t0 + t_flight) {
        track.grounded[f] = 0;
        const float lift = 0.04f * scale * LiftProfile((tf - t0) / t_flight);
        const float rise = pose.pelvis.y() - (open > 0.5f ? y_together : y_apart);
        for (int k = 0; k < 2; ++k) feet.ankle[k].y() += std::max(0.0f, rise) * 0.5f + lift;
      }
    }
    PlantFeet(s, feet, &pose);
    // Arms from hanging (raise 0) to overhead (raise 2.45) with the legs.
    for (int k = 0; k < 2; ++k) SetArm(k, 0.0f, 2.45f * open, 0.0f, 0.15f + 0.2f * open, &pose);
    track.frames[f] = pose;
  }
  return track;
}

}  // namespace motion_internal
}  // namespace smd
