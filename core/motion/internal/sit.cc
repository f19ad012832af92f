// Sitting down on a chair-height seat (the seat itself is not part of the clip) and,
// usually, standing back up: feet planted, hips back and down, trunk leaning forward
// through the transitions.
#include <algorithm>
#include <cmath>

#include "core/motion/internal/curves.h"
#include "core/motion/internal/pose_track.h"
#include "core/motion/internal/stance.h"

namespace smd {
namespace motion_internal {

PoseTrack GenerateSit(const GeneratorInput& in) {
  const Subject& s = *in.subject;
  const MotionVariation& v = in.variation;
  const float pace = std::clamp(v.speed * s.mass_factor, 0.55f, 1.4f);
  float t_down = 1.5f / pace, t_up = 1.4f / pace, t_hold = 0.8f / pace;
  const float idle = 0.3f;
  const float needed = idle + t_down + (v.return_to_start ? t_hold + t_up : 0.3f) + idle;
  const float squeeze = std::min(1.0f, in.duration() / needed);  // fit short clips
  t_down *= squeeze;
  t_up *= squeeze;
  t_hold *= squeeze;
  const float start = std::max(0.1f, 0.5f * (in.duration() - needed * squeeze)) + idle * squeeze;
  const float down_end = start + t_down;
  const float up_start = down_end + t_hold, up_end = up_start + t_up;
  const float yaw = v.initial_heading;
  const Eigen::Vector3f forward = HeadingDirection(yaw);

  const FramePose standing = StandingPose(s);
  const float y0 = standing.pelvis.y() - 0.005f;
  // Seat: thighs about horizontal over shins a little short of vertical.
  const float y_seat = s.ankle_height + 0.92f * s.shin + 0.04f;
  const float back = 0.8f * s.thigh;
  const StanceFeet feet = MakeStanceFeet(s, Eigen::Vector3f::Zero(), yaw, 0.03f);

  PoseTrack track;
  track.frames.resize(in.frames);
  track.grounded.assign(in.frames, 1);
  for (int f = 0; f < in.frames; ++f) {
    const float t = in.time(f);
    // Hips travel back a little before they sink; the lean peaks mid-transition.
    float back_w = SmootherStep(start, start + 0.8f * t_down, t);
    float down_w = SmootherStep(start + 0.2f * t_down, down_end, t);
    float lean = 0.5f * v.amplitude * Window(start, down_end, 0.5f * t_down, t);
    if (v.return_to_start) {
      back_w *= 1.0f - SmootherStep(up_start + 0.2f * t_up, up_end, t);
      down_w *= 1.0f - SmootherStep(up_start, up_end - 0.2f * t_up, t);
      lean += 0.6f * v.amplitude * Window(up_start, up_end, 0.5f * t_up, t);
    }
    FramePose pose = standing;
    // The pelvis takes under half the lean, the spine the rest: the root's axis-angle
    // holds the heading too, and at headings near pi a pelvis pitch p gives it a Z
    // component of about pi sin(p / 2), which leaves the root's +-0.6 limit above 0.38.
    pose.local[kPelvis] = RotY(yaw) * RotX(0.45f * lean - 0.1f * down_w);
    pose.local[kSpine1] = RotX(0.3f * lean + 0.08f * down_w);
    pose.local[kSpine2] = RotX(0.3f * lean);
    pose.local[kSpine3] = RotX(0.2f * lean);
    pose.local[kNeck] = RotX(-0.4f * lean);
    pose.pelvis = Eigen::Vector3f(0, y0 + (y_seat - y0) * down_w, 0) - forward * back * back_w;
    PlantFeet(s, feet, &pose);
    // Arms reach forward for balance during the transitions and rest on the thighs.
    for (int k = 0; k < 2; ++k) {
      SetArm(k, 1.2f * lean + 0.5f * down_w, 0.1f, 0.0f, 0.2f + 0.7f * down_w, &pose);
    }
    track.frames[f] = pose;
  }
  return track;
}

}  // namespace motion_internal
}  // namespace smd
