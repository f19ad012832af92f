// Jumps with both feet, in place or forward: crouch, push-off, ballistic flight,
// landing absorption. Jump height falls with mass per size (see Subject::mass_factor).
#include <algorithm>
#include <cmath>

#include "core/motion/internal/curves.h"
#include "core/motion/internal/pose_track.h"
#include "core/motion/internal/stance.h"
#include "core/motion/internal/two_bone_ik.h"

namespace smd {
namespace motion_internal {

PoseTrack GenerateJump(const GeneratorInput& in) {
  const Subject& s = *in.subject;
  const MotionVariation& v = in.variation;
  const float scale = s.leg_length / kReferenceLegLength;
  const float mf2 = s.mass_factor * s.mass_factor;
  // Apex of the pelvis above standing: 0.22 m for the reference adult, proportional to
  // leg length and to strength per weight (~1 / mass at equal size).
  const float height = std::clamp(0.22f * scale * v.amplitude * mf2, 0.05f, 0.45f);
  const float v0 = std::sqrt(2 * kGravity * height);
  const float flight = 2 * v0 / kGravity;
  const float crouch = std::clamp((0.10f + 0.06f * v.amplitude) * scale, 0.06f, 0.2f);
  const float pace = std::clamp(v.speed * s.mass_factor, 0.6f, 1.4f);
  const float t_crouch = 0.45f / pace, t_push = 0.22f, t_absorb = 0.3f, t_recover = 0.45f / pace;
  const float per_jump = t_crouch + t_push + flight + t_absorb + t_recover;
  const int jumps = std::max(1, std::min(v.repetitions,
                                         static_cast<int>((in.duration() - 0.3f) / per_jump)));
  const float lead = std::max(0.15f, 0.5f * (in.duration() - jumps * per_jump));

  const FramePose standing = StandingPose(s);
  const float y0 = standing.pelvis.y() - 0.005f;
  const Eigen::Vector3f forward = HeadingDirection(v.initial_heading);
  KnotCurve height_curve, travel_curve, arm_curve;
  struct Flight {
    float t0, t1;
  };
  std::vector<Flight> flights;
  height_curve.Add(0, y0);
  travel_curve.Add(0, 0);
  arm_curve.Add(0, 0);
  float t = lead;
  for (int j = 0; j < jumps; ++j) {
    const float dist = j * v.travel;
    height_curve.Add(t, y0);
    travel_curve.Add(t, dist);
    arm_curve.Add(t, 0);
    height_curve.Add(t + t_crouch, y0 - crouch);
    arm_curve.Add(t + t_crouch, -0.5f);
    const float takeoff = t + t_crouch + t_push;
    height_curve.Add(takeoff, y0, v0);  // Hermite through (y, v) matches the parabola
    height_curve.Add(takeoff + flight, y0, -v0);
    arm_curve.Add(takeoff, 0.9f * v.amplitude);
    arm_curve.Add(takeoff + 0.5f * flight, 1.3f * v.amplitude);
    arm_curve.Add(takeoff + flight, 1.0f);
    travel_curve.Add(t + t_crouch, dist);
    travel_curve.Add(takeoff + flight + t_absorb, dist + v.travel);
    flights.push_back({takeoff, takeoff + flight});
    height_curve.Add(takeoff + flight + t_absorb, y0 - 0.6f * crouch);
    arm_curve.Add(takeoff + flight + t_absorb, 0.3f);
    t = takeoff + flight + t_absorb + t_recover;
    height_curve.Add(t, y0);
    arm_curve.Add(t, 0);
  }

  PoseTrack track;
  track.frames.resize(in.frames);
  track.grounded.assign(in.frames, 1);
  for (int f = 0; f < in.frames; ++f) {
    const float tf = in.time(f);
    FramePose pose = standing;
    // Feet: planted at the jump's start or end; in flight they follow the body and tuck.
    int jump_index = 0;
    float flight_s = -1;
    for (size_t j = 0; j < flights.size(); ++j) {
      if (tf >= flights[j].t0) jump_index = static_cast<int>(j) + 1;
      if (tf > flights[j].t0 && tf < flights[j].t1) {
        flight_s = (tf - flights[j].t0) / (flights[j].t1 - flights[j].t0);
        jump_index = static_cast<int>(j);
      }
    }
    const float y = height_curve.At(tf);
    const float depth = std::max(0.0f, y0 - y) / crouch;  // 0 standing, 1 deepest crouch
    pose.local[kPelvis] = RotY(v.initial_heading) * RotX(0.45f * depth);
    pose.local[kSpine2] = RotX(0.15f * depth);
    pose.local[kNeck] = RotX(-0.4f * depth);
    pose.pelvis = Eigen::Vector3f(0, y, 0) + forward * travel_curve.At(tf);
    const float lean_back = 0.08f * depth;  // hips move back over the heels as they sink
    pose.pelvis -= forward * lean_back;
    StanceFeet feet = MakeStanceFeet(s, forward * (jump_index * v.travel), v.initial_heading);
    if (flight_s >= 0) {
      const StanceFeet next =
          MakeStanceFeet(s, forward * ((jump_index + 1) * v.travel), v.initial_heading);
      const float a = SmootherStep(0.0f, 1.0f, flight_s);
      const float rise = y - y0;  // the body's height above takeoff
      for (int k = 0; k < 2; ++k) {
        feet.ankle[k] = (1 - a) * feet.ankle[k] + a * next.ankle[k];
        feet.ankle[k].y() += rise + 0.3f * height * LiftProfile(flight_s);  // tucked
      }
      track.grounded[f] = 0;
    }
    PlantFeet(s, feet, &pose);
    const float arm = arm_curve.At(tf);
    for (int k = 0; k < 2; ++k) SetArm(k, arm, 0.0f, 0.0f, 0.2f + 0.2f * depth, &pose);
    track.frames[f] = pose;
  }
  return track;
}

}  // namespace motion_internal
}  // namespace smd
