// Crawling on hands and knees: trunk pitched forward so that the arms (vertical) and
// thighs (vertical) support it, diagonal limb pairs in phase (left hand with right
// knee), each limb sweeping back at the body's speed in stance so that knees and hands
// stay nearly in place, and lifting (hip abduction, elbow bend) in swing.
#include <algorithm>
#include <cmath>

#include "core/motion/internal/curves.h"
#include "core/motion/internal/ground_path.h"
#include "core/motion/internal/pose_track.h"
#include "core/motion/internal/stance.h"

namespace smd {
namespace motion_internal {
namespace {

// Stroke angle over one cycle in [0, 1): linear from +a to -a over the stance fraction
// `duty`, then back along a cubic whose end slopes match the stance slope (C1).
float Stroke(float u, float duty, float a) {
  const float slope = -2 * a / duty;  // rad per cycle
  if (u < duty) return a + slope * u;
  return Hermite(-a, slope, a, slope, 1 - duty, u - duty);
}

// rad: shins above the horizontal, rising from the knee towards the ankle.
constexpr float kShinRise = 0.15f;

}  // namespace

PoseTrack GenerateCrawl(const GeneratorInput& in) {
  const Subject& s = *in.subject;
  const MotionVariation& v = in.variation;
  const float scale = s.leg_length / kReferenceLegLength;
  const float speed = std::clamp(0.3f * std::sqrt(scale) * v.speed * s.mass_factor, 0.12f, 0.5f);
  const float cycle_hz = std::clamp(0.8f * v.speed * s.mass_factor / std::sqrt(scale), 0.5f, 1.2f);
  const float duty = 0.7f;
  const GroundPath path(v, in.duration(), speed, 0.8f);

  // Trunk pitch so that straight arms and vertical thighs both reach the ground:
  // shoulder height - hip height = trunk length * cos(pitch).
  // Shoulder to the palm's lowest point; measured on the procedural body, so that after
  // grounding both the hands and the fronts of the knees touch the ground.
  const float arm = s.arm_length + 0.133f;
  const float thigh = s.thigh + 0.06f;      // hip to the front of the knee
  const float trunk = s.rest[kLShoulder].y() - s.rest[kLHip].y();
  const float pitch = std::acos(std::clamp((arm - thigh) / trunk, 0.05f, 0.8f));
  // Stroke amplitudes: the knee and hand move back by speed * stance time.
  const float stance_time = duty / cycle_hz;
  const float leg_amp = std::min(0.45f, 0.5f * speed * stance_time / s.thigh);
  const float arm_amp = std::min(0.45f, 0.5f * speed * stance_time / arm);

  const FramePose standing = StandingPose(s);
  PoseTrack track;
  track.frames.resize(in.frames);
  track.grounded.assign(in.frames, 1);
  for (int f = 0; f < in.frames; ++f) {
    const float t = in.time(f);
    const float ratio = path.SpeedRatio(t);
    const float phase = cycle_hz * t + v.phase;
    FramePose pose = standing;
    pose.local[kPelvis] = RotY(path.Heading(t)) * RotX(pitch);
    pose.pelvis = path.Position(t) + Eigen::Vector3f(0, thigh, 0);
    pose.local[kNeck] = RotX(-0.45f);
    pose.local[kHead] = RotX(-0.35f);
    for (int k = 0; k < 2; ++k) {
      const float side = k == 0 ? 1.0f : -1.0f;
      // Left knee with right hand: the leg's phase is the opposite arm's.
      const float leg_u = phase + 0.5f * k - std::floor(phase + 0.5f * k);
      const float arm_u = phase + 0.5f * (1 - k) - std::floor(phase + 0.5f * (1 - k));
      const float leg_swing = leg_u < duty ? 0.0f : LiftProfile((leg_u - duty) / (1 - duty));
      const float arm_swing = arm_u < duty ? 0.0f : LiftProfile((arm_u - duty) / (1 - duty));
      // Thigh vertical (hip flexion equal to the trunk pitch) plus the stroke (+X is back).
      const float stroke = ratio * Stroke(leg_u, duty, leg_amp);
      pose.local[kLHip + k] = RotZ(side * 0.3f * ratio * leg_swing) * RotX(-pitch - stroke);
      // Shins rise slightly backwards from the knee, so the front of the knee is the
      // lowest point of the leg (a knee flexion below pi/2 pointed the shins down and
      // put the toes lowest: grounding then left the knees and hands in the air). The
      // feet are pointed (ankle near its plantarflexion limit) to trail the shins.
      pose.local[kLKnee + k] = RotX(0.5f * kPi + kShinRise);
      pose.local[kLAnkle + k] = RotX(0.85f);
      const float reach = ratio * Stroke(arm_u, duty, arm_amp);
      SetArm(k, pitch + reach, 0.1f, 0.0f, 0.1f + 0.6f * ratio * arm_swing, &pose);
      pose.local[kLWrist + k] = RotZ(side * -0.2f);  // palms flatter on the ground
    }
    track.frames[f] = pose;
  }
  return track;
}

}  // namespace motion_internal
}  // namespace smd
