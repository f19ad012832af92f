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
  // pendulum (sqrt of leg length) and slower for heavier bodies. At least 0.8 s: the arms
  // sweep 2.45 rad in half a period, which at 20 fps keeps them under 0.5 rad per frame.
  const float period = std::clamp(1.0f * std::sqrt(scale) / (v.speed * s.mass_factor), 0.8f, 1.6f);
  const float t_ground = 0.3f * period, t_flight = 0.2f * period;
  const int reps = std::max(1, std::min(v.repetitions,
                                        static_cast<int>((in.duration() - 0.4f) / period)));
  const float lead = std::max(0.2f, 0.5f * (in.duration() - reps * period - t_ground));
  const float spread = 0.2f * scale * v.amplitude * s.mass_factor;  // m per foot, outwards
  const float yaw = v.initial_heading;

  const FramePose standing = StandingPose(s);
  // Knees bent on the ground rather than nearly straight: the hips land at ~1 m/s, and
  // near full extension the knee angle is so sensitive to the hip height
  // (d ~ cos(bend / 2), d(bend)/dd ~ 1 / sin(bend / 2)) that landing there snapped the
  // knees. 3 cm below standing still landed at a knee of ~0.3 rad (seed 1 accel 0.34 at
  // touch-down); 8 cm lands at ~0.6 rad, where the same hip speed bends it half as fast
  // per cm (worst accel 0.25), and the legs apart reach at most 95% of their length.
  const float y_together = standing.pelvis.y() - 0.08f * scale;
  const StanceFeet apart_feet = MakeStanceFeet(s, Eigen::Vector3f::Zero(), yaw, spread);
  const float y_apart = std::min(
      y_together, ReachableHeight(s, kLHip, Eigen::Vector3f::Zero(), RotY(yaw),
                                  apart_feet.ankle[0], 0.95f));
  // Ground phases alternate together (even) / apart (odd); flights are parabolas between
  // their heights, so the Hermite knots carry the ballistic velocities.
  const int phases = 2 * reps + 1;
  // The feet open and close in flight (openness); the arms travel over the whole ground
  // phase and flight between the middles of two ground phases (arm_open). Moving the
  // arms only in flight (0.14-0.32 s) swung the shoulders by 2.45 rad in 3-6 frames, up
  // to 0.8 rad per frame.
  KnotCurve height, openness, arm_open;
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
    arm_open.Add(t + 0.5f * t_ground, apart ? 1.0f : 0.0f);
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
  track.repetitions = reps;  // may be fewer than asked: captions count these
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
        // Rise above the ground height blended as the feet open (smooth in time; picking
        // one end's height by `open > 0.5` jumped mid-flight).
        const float rise = pose.pelvis.y() - (y_together + (y_apart - y_together) * open);
        // No max(0, rise): its kink at takeoff started the knees folding at full rate.
        for (int k = 0; k < 2; ++k) feet.ankle[k].y() += 0.5f * rise + lift;
      }
    }
    PlantFeet(s, feet, &pose);
    // Arms from hanging (raise 0) to overhead (raise 2.45) with the legs.
    const float arms = arm_open.At(tf);
    for (int k = 0; k < 2; ++k) SetArm(k, 0.0f, 2.45f * arms, 0.0f, 0.15f + 0.2f * arms, &pose);
    track.frames[f] = pose;
  }
  return track;
}

}  // namespace motion_internal
}  // namespace smd
