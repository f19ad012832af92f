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
    float t0, t1;      // takeoff and landing (s)
    float bottom, end;  // the crouch's lowest point and the end of the landing absorption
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
    // Arms back before the crouch's bottom, so that their forward swing spans more than
    // the push (ending it at the bottom left 0.22 s for ~1.5 rad: 0.3 rad/frame^2).
    arm_curve.Add(t + 0.75f * t_crouch, -0.5f);
    const float takeoff = t + t_crouch + t_push;
    height_curve.Add(takeoff, y0, v0);  // Hermite through (y, v) matches the parabola
    height_curve.Add(takeoff + flight, y0, -v0);
    arm_curve.Add(takeoff, 0.9f * v.amplitude);
    arm_curve.Add(takeoff + 0.5f * flight, 1.3f * v.amplitude);
    arm_curve.Add(takeoff + flight, 1.0f);
    travel_curve.Add(t + t_crouch, dist);
    travel_curve.Add(takeoff + flight + t_absorb, dist + v.travel);
    flights.push_back({takeoff, takeoff + flight, t + t_crouch, takeoff + flight + t_absorb});
    height_curve.Add(takeoff + flight + t_absorb, y0 - 0.6f * crouch);
    arm_curve.Add(takeoff + flight + t_absorb, 0.3f);
    t = takeoff + flight + t_absorb + t_recover;
    height_curve.Add(t, y0);
    arm_curve.Add(t, 0);
  }

  PoseTrack track;
  track.repetitions = jumps;  // may be fewer than asked: captions count these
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
    // 0 standing, 1 deepest crouch, slightly negative in flight (a little back arch). A
    // soft-plus rather than max(0, y0 - y): the hips pass y0 at ~2 m/s at takeoff and
    // landing, and the kink of max() started the pelvis pitch at 0.35 rad per frame
    // from one frame to the next (hip accel over 0.3 rad/frame^2).
    const float soft = 0.06f * scale;
    const float depth =
        soft * (std::log1p(std::exp((y0 - y) / soft)) - std::log(2.0f)) / crouch;
    pose.local[kPelvis] = RotY(v.initial_heading) * RotX(0.45f * depth);
    pose.local[kSpine2] = RotX(0.15f * depth);
    pose.local[kNeck] = RotX(-0.4f * depth);
    pose.pelvis = Eigen::Vector3f(0, y, 0) + forward * travel_curve.At(tf);
    const float lean_back = 0.08f * depth;  // hips move back over the heels as they sink
    pose.pelvis -= forward * lean_back;
    StanceFeet feet = MakeStanceFeet(s, forward * (jump_index * v.travel), v.initial_heading);
    float tuck = 0;
    if (flight_s >= 0) {
      const StanceFeet next =
          MakeStanceFeet(s, forward * ((jump_index + 1) * v.travel), v.initial_heading);
      const float a = SmootherStep(0.0f, 1.0f, flight_s);
      for (int k = 0; k < 2; ++k) feet.ankle[k] = (1 - a) * feet.ankle[k] + a * next.ankle[k];
      tuck = 0.3f * height * LiftProfile(flight_s);
      track.grounded[f] = 0;
    }
    // Push-off and landing on the balls of the feet. The hips would otherwise rise at
    // takeoff speed (~2 m/s) with the feet flat, straightening the knees to full
    // extension, where the knee angle is extremely sensitive to the hip height
    // (d ~ cos(bend / 2)), so the knees snapped at takeoff and landing. Instead the ankles
    // rise by a soft-plus of the hip height above y_knee, so the legs see a smooth minimum
    // of the hip height and y_knee (knees at ~0.6 rad); on the ground the rise is a roll
    // of the foot about its ball (heel rise), in flight it carries the feet with the
    // body. It is switched on between the bottom of the crouch and the end of the
    // landing absorption, when the hips are well below y_knee (so standing stays flat).
    float gate = 0;
    for (const Flight& fl : flights) {
      const float on = SmootherStep(fl.bottom - 0.3f * t_crouch, fl.bottom + 0.3f * t_push, tf);
      const float off =
          SmootherStep(fl.t1 + 0.5f * t_absorb, fl.end + 0.3f * t_recover, tf);
      gate = std::max(gate, on * (1.0f - off));
    }
    const float y_knee = y0 - 0.035f * scale, width = 0.04f * scale;
    const float rise = gate * width * std::log1p(std::exp((y - y_knee) / width));
    for (int k = 0; k < 2; ++k) {
      const float pitch = HeelRisePitch(s, k, rise, /*max_pitch=*/0.6f);
      Eigen::Vector3f ankle;
      Eigen::Quaternionf rotation;
      RollFootAboutBall(s, k, feet.ankle[k], v.initial_heading, pitch, &ankle, &rotation);
      // What the roll does not lift (none at small rises, the rest in flight) is lifted
      // straight up; HeelRisePitch never rolls further than `rise` needs.
      ankle.y() += std::max(0.0f, feet.ankle[k].y() + rise - ankle.y()) + tuck;
      SolveLegIk(s, kLHip + k, ankle, rotation, forward, &pose);
      pose.local[kLFoot + k] = RotX(-0.8f * pitch);  // toes stay on the ground
    }
    const float arm = arm_curve.At(tf);
    for (int k = 0; k < 2; ++k) SetArm(k, arm, 0.0f, 0.0f, 0.2f + 0.2f * depth, &pose);
    track.frames[f] = pose;
  }
  return track;
}

}  // namespace motion_internal
}  // namespace smd
