// Walking and running: footstep planning on a ground path, planted stance feet with heel
// rise about the ball of the foot, swing arcs, and the pelvis height limited by leg reach.
#include <algorithm>
#include <cmath>
#include <vector>

#include "core/motion/internal/curves.h"
#include "core/motion/internal/ground_path.h"
#include "core/motion/internal/pelvis_height.h"
#include "core/motion/internal/pose_track.h"
#include "core/motion/internal/stance.h"
#include "core/motion/internal/two_bone_ik.h"

namespace smd {
namespace motion_internal {
namespace {

struct GaitParams {
  float top_speed;    // m/s
  float step_length;  // m, one step (half a cycle)
  float cycle_hz;     // gait cycles per second (two steps)
  float duty;         // fraction of a cycle each foot is in stance
  float lift;         // m, swing apex of the ankle above its straight path
  float heel_rise;    // rad, foot pitch about the ball at toe-off
  float toe_up;       // rad, toes raised before heel strike
  float track_half_width;  // m, lateral offset of each footprint from the path
  float crouch;       // m, mean pelvis lowering from standing
  float bob;          // m, vertical pelvis oscillation (two per cycle)
  float sway;         // m, lateral pelvis sway towards the stance foot
  float lean;         // rad, forward pitch of the pelvis
  float arm_swing;    // rad, shoulder swing amplitude
  float elbow;        // rad, mean elbow flexion
  float pelvis_yaw;   // rad, pelvis rotation amplitude
  float swing_knee;   // rad, peak knee flexion imposed in swing
  // Fraction of full leg reach the pelvis may use. Walking keeps more knee flexion in
  // stance (0.94): near full extension a knee's angle is hypersensitive to the hip-ankle
  // distance and snapped at heel strike. Running lands on a more flexed knee anyway and
  // needs the reach for its longer strides (0.98).
  float reach;
  bool run;
};

// Most sideways (centripetal) acceleration a walker or runner takes on a turn, m/s^2:
// people slow down for tight turns. At the turn's peak heading rate the speed is held to
// a / rate. Faster, the legs of walks around 1.2 m circles at 1.6 m/s moved by up to
// 0.77 rad per frame (beyond what the CMU captures do) and the ankles left their limits.
constexpr float kMaxWalkTurnAccel = 0.3f * kGravity, kMaxRunTurnAccel = 0.6f * kGravity;

GaitParams MakeParams(const Subject& s, const MotionVariation& v, float duration, bool run,
                      float* pace) {
  GaitParams p;
  p.run = run;
  const float l = s.leg_length;
  const float scale = l / kReferenceLegLength;
  // Equal Froude number v^2 / (g l) means dynamically similar gaits: speed grows with
  // sqrt(leg length). Heavier-than-size bodies choose lower Froude numbers.
  const float asked = (run ? 1.0f : 0.22f) * v.speed * s.mass_factor * s.mass_factor;
  const float min_froude = run ? 0.4f : 0.05f, max_froude = run ? 2.2f : 0.42f;
  float froude = asked;
  // The heading follows a SmootherStep, whose peak rate is 15/8 of its mean.
  const float span = std::max(v.turn_end - v.turn_start, 1e-3f) * duration;
  const float peak_rate = 1.875f * std::abs(v.turn) / span;
  if (peak_rate > 1e-3f) {
    const float max_speed = (run ? kMaxRunTurnAccel : kMaxWalkTurnAccel) / peak_rate;
    froude = std::min(froude, max_speed * max_speed / (kGravity * l));
  }
  froude = std::clamp(froude, min_froude, max_froude);
  *pace = froude < std::clamp(asked, min_froude, max_froude) ? v.speed * froude / asked : 0.0f;
  p.top_speed = std::sqrt(froude * kGravity * l);
  // Step length relative to leg length grows with speed (slower cadence growth):
  // walking 0.78 l at Fr 0.25, running 1.1 l at Fr 1.
  p.step_length = run ? l * 1.1f * std::pow(froude, 0.45f) : l * 1.18f * std::pow(froude, 0.3f);
  p.cycle_hz = p.top_speed / (2 * p.step_length);
  p.duty = run ? std::clamp(0.38f - 0.05f * (froude - 1.0f), 0.3f, 0.42f)
               : std::clamp(0.64f - 0.15f * (froude - 0.22f), 0.58f, 0.68f);
  const float amp = v.amplitude;
  // Lower lifts bend the swing knee less as the ankle passes under the hip (it peaked at
  // 1.35 rad and then had to extend by 0.7 rad per frame before heel strike); lower still
  // and the toes stay within the ground-contact band as the foot starts to travel.
  p.lift = (run ? 0.11f : 0.06f) * scale * (0.8f + 0.2f * amp);
  p.heel_rise = run ? 0.55f : 0.45f;
  p.toe_up = run ? 0.1f : 0.2f;
  p.track_half_width = s.hip_half_width * (run ? 0.55f : 0.85f);
  p.crouch = (run ? 0.035f : 0.008f) * scale;
  p.bob = (run ? 0.03f : 0.012f) * scale * amp;
  p.sway = (run ? 0.008f : 0.02f) * scale;
  p.lean = run ? 0.12f + 0.04f * (froude - 1.0f) : 0.03f;
  p.arm_swing = (run ? 0.55f : 0.3f) * amp * std::min(1.0f, std::sqrt(froude / (run ? 1.0f : 0.22f)));
  p.elbow = run ? 1.4f : 0.3f;
  p.pelvis_yaw = (run ? 0.1f : 0.08f) * amp;
  p.swing_knee = run ? 1.1f : 0.7f;
  p.reach = run ? 0.98f : 0.94f;
  return p;
}

struct Footprint {
  Eigen::Vector3f ankle;  // world ankle position with the foot flat on the ground
  float yaw;
};

struct FootTarget {
  Eigen::Vector3f ankle;
  Eigen::Quaternionf rotation;
  float toe_bend;  // rad, foot joint (toes) local +X rotation
  bool stance;
  float relax;     // 0 in stance, up to 1 mid-swing: how much leg reach may be ignored
  float yaw;       // rad, the foot's heading (toe direction about +Y)
  // rad, least knee flexion: 0 in stance, a smooth bump in swing. Without it the swing
  // knee only bends where the hip-ankle distance dips below the leg's reach, and near full
  // extension the knee angle is extremely sensitive to that distance (d ~ cos(bend / 2)),
  // so the knee popped by > 1 rad in the one frame where the ankle passed under the hip.
  float min_knee;
};

class GaitPlanner {
 public:
  GaitPlanner(const Subject& s, const GaitParams& p, const GroundPath& path, float phase0)
      : s_(s), p_(p), path_(path), phase0_(phase0) {}

  // Gait phase of foot k (0 left, 1 right; the right foot half a cycle later).
  float FootPhase(int k, float t) const { return p_.cycle_hz * t + phase0_ - 0.5f * k; }

  // When foot k's stance n is at its middle, where its footprint is taken.
  float PrintTime(int k, int n) const {
    return (n + 0.5f * p_.duty + 0.5f * k - phase0_) / p_.cycle_hz;
  }

  Footprint Print(int k, int n) const { return PrintAt(k, PrintTime(k, n)); }

  // Foot k's footprint were it taken at time t: beside the path, facing along it.
  Footprint PrintAt(int k, float t) const {
    const float yaw = path_.Heading(t);
    const Eigen::Vector3f left(std::cos(yaw), 0.0f, -std::sin(yaw));  // +X rotated by yaw
    const float side = k == 0 ? 1.0f : -1.0f;
    const float toe_out = p_.run ? 0.0f : 0.06f;
    Footprint f;
    f.ankle = path_.Position(t) + side * p_.track_half_width * left +
              Eigen::Vector3f(0, s_.ankle_height, 0);
    f.yaw = yaw + side * toe_out;
    return f;
  }

  // How far the step after stance n goes, relative to the nominal step: small steps
  // (starting, stopping) lift the foot and roll over the toes less.
  float StepRatio(int k, int n) const {
    const float d = (Print(k, n + 1).ankle - Print(k, n).ankle).norm();
    return std::clamp(d / (2 * p_.step_length), 0.0f, 1.0f);
  }

  // The foot flat at `print` rotated by `pitch` about the ball of the foot (on the ground).
  void RollAboutBall(int k, const Footprint& print, float pitch, Eigen::Vector3f* ankle,
                     Eigen::Quaternionf* rotation) const {
    RollFootAboutBall(s_, k, print.ankle, print.yaw, pitch, ankle, rotation);
  }

  FootTarget Evaluate(int k, float t) const {
    const float phase = FootPhase(k, t);
    const int n = static_cast<int>(std::floor(phase));
    const float u = phase - n;
    const Footprint here = Print(k, n);
    const float ratio = StepRatio(k, n);
    const float rise = p_.heel_rise * ratio;
    FootTarget out;
    if (u < p_.duty) {
      const float pitch = rise * SmootherStep(0.5f * p_.duty, p_.duty, u);
      RollAboutBall(k, here, pitch, &out.ankle, &out.rotation);
      out.toe_bend = -0.8f * pitch;
      out.stance = true;
      out.relax = 0.0f;
      out.yaw = here.yaw;
      out.min_knee = 0.0f;
      return out;
    }
    const float sw = (u - p_.duty) / (1.0f - p_.duty);
    const Footprint next = Print(k, n + 1);
    Eigen::Vector3f start;
    Eigen::Quaternionf unused;
    RollAboutBall(k, here, rise, &start, &unused);
    // The foot leaves the ground before it travels and stops travelling before it lands,
    // so no vertex near the ground moves horizontally (the skating metric's contact band).
    // Horizontal travel: a cubic ease over the middle 90% of the swing. The former quintic
    // over the middle 70% peaked at 2.7x the mean swing speed (~0.45 m/frame at 20 fps,
    // far above a real swing foot's ~0.25) and swung the thigh by ~1 rad in one frame.
    const float ac = std::clamp((sw - 0.05f) / 0.9f, 0.0f, 1.0f);
    const float a = ac * ac * (3.0f - 2.0f * ac);
    out.ankle = (1 - a) * start + a * next.ankle;
    // On a curved path the swing foot follows the curve, not the chord between its two
    // footprints: the chord of the outer foot cuts inside the pelvis's arc, and on tight
    // turns the hip adducted past its limit to reach it mid-swing. The offset is the
    // footprint curve's bulge from that chord (0 at both ends, and on straight paths).
    const float t0 = PrintTime(k, n), t1 = PrintTime(k, n + 1);
    const Eigen::Vector3f bulge = PrintAt(k, t0 + a * (t1 - t0)).ankle -
                            ((1 - a) * here.ankle + a * next.ankle);
    // Only across the chord: along it the time-parametrised curve runs ahead of the
    // foot's easing where the path slows down (stops), and the foot slid as it landed.
    // Weighted by the lift, so that near the ground the foot still moves as before (a
    // sideways start made the toes, still in the contact band, skate by up to 8 mm more).
    const Eigen::Vector3f chord = next.ankle - here.ankle;
    const Eigen::Vector3f across = Eigen::Vector3f(-chord.z(), 0.0f, chord.x());
    if (across.norm() > 1e-4f) {
      const Eigen::Vector3f side = across.normalized();
      out.ankle += LiftProfile(sw) * side.dot(bulge) * side;
    }
    out.ankle.y() += p_.lift * ratio * LiftProfile(sw);
    const float pitch = rise * (1.0f - SmootherStep(0.0f, 0.45f, sw)) -
                        p_.toe_up * ratio * Window(0.35f, 1.0f, 0.3f, sw);
    out.yaw = (1 - a) * here.yaw + a * next.yaw;
    out.rotation = RotY(out.yaw) * RotX(pitch);
    out.min_knee = p_.swing_knee * ratio * LiftProfile(sw);
    out.toe_bend = -0.8f * rise * (1.0f - SmootherStep(0.0f, 0.3f, sw));
    out.stance = false;
    out.relax = LiftProfile(sw);
    return out;
  }

 private:
  const Subject& s_;
  const GaitParams& p_;
  const GroundPath& path_;
  float phase0_;
};

}  // namespace

PoseTrack GenerateLocomotion(const GeneratorInput& in, bool run) {
  const Subject& s = *in.subject;
  const MotionVariation& v = in.variation;
  PoseTrack track;
  const GaitParams p = MakeParams(s, v, in.duration(), run, &track.speed);
  const GroundPath path(v, in.duration(), p.top_speed, run ? 1.2f : 1.0f);
  const GaitPlanner planner(s, p, path, v.phase);
  const FramePose standing = StandingPose(s);
  const float stand_height = standing.pelvis.y();

  track.frames.resize(in.frames);
  track.grounded.resize(in.frames);
  // Pelvis height, first pass: per frame the lowest of the preferred height and what each
  // leg reaches (a swing leg relaxed), then smoothed in time. The reach limit of a
  // landing leg falls fast in the last swing frames (its foot far ahead, its relaxation
  // ending), and following it frame by frame dropped the pelvis by > 10 cm in one frame,
  // which the knees then absorbed as a > 0.7 rad/frame jump. An erosion (running minimum
  // over +-2r frames) followed by two box blurs of radius r stays at or below every
  // frame's limit (each output averages minima over windows that contain that frame)
  // and is C1 in time. That is only the starting point: SmoothPelvisHeights then moves
  // the height, under the same per-frame limits, to where the leg joints accelerate least
  // (a C1 height still made the knees snap at heel strike, see pelvis_height.h).
  const int r = std::max(1, static_cast<int>(std::lround(0.05f * in.fps)));
  // What each frame's pose is built from, all but the pelvis height: computed once, as
  // the height fit below poses every frame's legs many times.
  struct GaitFrame {
    float ratio, cycle, mid, heading, yaw_osc;
    Eigen::Quaternionf root;  // heading, pelvis rotation against the swinging leg, lean
    Eigen::Vector3f pelvis;   // y: 0, the height is chosen later
    FootTarget feet[2];
  };
  std::vector<GaitFrame> frames(in.frames);
  std::vector<float> height(in.frames), preferred_height(in.frames);
  for (int f = 0; f < in.frames; ++f) {
    const float t = in.time(f);
    GaitFrame& g = frames[f];
    g.ratio = path.SpeedRatio(t);
    const float phase = planner.FootPhase(0, t);
    g.cycle = 2 * kPi * phase;
    g.mid = 2 * kPi * (phase - 0.5f * p.duty);  // 0 at left mid-stance
    g.heading = path.Heading(t);
    g.yaw_osc = -p.pelvis_yaw * g.ratio * std::cos(g.cycle);
    g.root = RotY(g.heading + g.yaw_osc) * RotX(p.lean * g.ratio);
    const Eigen::Vector3f left(std::cos(g.heading), 0.0f, -std::sin(g.heading));
    g.pelvis = path.Position(t) + p.sway * g.ratio * std::cos(g.mid) * left;
    for (int k = 0; k < 2; ++k) g.feet[k] = planner.Evaluate(k, t);
    // Walking vaults over the stance leg (highest at mid-stance), running compresses it
    // (lowest at mid-stance); then no higher than both legs can reach.
    const float bob_sign = run ? -1.0f : 1.0f;
    float candidates[3];
    candidates[0] = stand_height - p.crouch * g.ratio +
                    bob_sign * p.bob * g.ratio * std::cos(2 * g.mid) - 0.005f;
    for (int k = 0; k < 2; ++k) {
      candidates[1 + k] = ReachableHeight(s, kLHip + k, g.pelvis, g.root, g.feet[k].ankle, p.reach) +
                          0.5f * g.feet[k].relax;
    }
    height[f] = SmoothMin(candidates, 3, 0.01f);
    preferred_height[f] = candidates[0];
  }
  const auto clamp_frame = [&](int g) { return std::clamp(g, 0, in.frames - 1); };
  std::vector<float> eroded(in.frames), tmp(in.frames);
  for (int f = 0; f < in.frames; ++f) {
    float m = height[f];
    for (int d = -2 * r; d <= 2 * r; ++d) m = std::min(m, height[clamp_frame(f + d)]);
    eroded[f] = m;
  }
  for (int pass = 0; pass < 2; ++pass) {
    for (int f = 0; f < in.frames; ++f) {
      float sum = 0;
      for (int d = -r; d <= r; ++d) sum += eroded[clamp_frame(f + d)];
      tmp[f] = sum / (2 * r + 1);
    }
    eroded.swap(tmp);
  }

  // The standing pose with frame f's root at pelvis height h and its legs solved.
  const auto legs_at = [&](int f, float h) {
    const GaitFrame& g = frames[f];
    FramePose pose = standing;
    pose.local[kPelvis] = g.root;
    pose.pelvis = g.pelvis;
    pose.pelvis.y() = h;
    for (int k = 0; k < 2; ++k) {
      // The kneecap faces between the body's heading and the foot's: on a turn a planted
      // foot keeps the yaw it landed with while the body turns on, and facing the knee
      // along the heading alone put the whole difference into the ankle's twist.
      SolveLegIk(s, kLHip + k, g.feet[k].ankle, g.feet[k].rotation,
                 HeadingDirection(0.5f * (g.heading + g.feet[k].yaw)), &pose, g.feet[k].min_knee);
      pose.local[kLFoot + k] = RotX(g.feet[k].toe_bend);
    }
    return pose;
  };
  // The leg angles the fit smooths: axis-angle of both hips, knees and ankles.
  std::vector<float> preferred(in.frames);
  for (int f = 0; f < in.frames; ++f) preferred[f] = std::min(preferred_height[f], height[f]);
  const std::vector<float> heights = SmoothPelvisHeights(
      height, preferred, eroded, in.fps, [&](int f, float h) {
        const FramePose pose = legs_at(f, h);
        Eigen::VectorXf angles(18);
        for (int k = 0; k < 2; ++k) {
          for (int j = 0; j < 3; ++j) {
            angles.segment<3>(9 * k + 3 * j) = ToAxisAngle(pose.local[kLHip + k + 3 * j]);
          }
        }
        return angles;
      });
  for (int f = 0; f < in.frames; ++f) {
    const GaitFrame& g = frames[f];
    FramePose pose = legs_at(f, heights[f]);
    track.grounded[f] = (g.feet[0].stance || g.feet[1].stance) ? 1 : 0;
    // Trunk: counter-rotation of the chest, a little extra lean when running, head level.
    pose.local[kSpine1] = RotY(-0.4f * g.yaw_osc);
    pose.local[kSpine3] = RotY(-0.8f * g.yaw_osc) * RotX(run ? 0.05f * g.ratio : 0.0f);
    pose.local[kNeck] = RotX(-0.6f * p.lean * g.ratio);
    // Arms swing against the legs: the left arm is back when the left foot strikes.
    for (int k = 0; k < 2; ++k) {
      const float side = k == 0 ? 1.0f : -1.0f;
      const float forward = -p.arm_swing * g.ratio * std::cos(g.cycle - kPi * k);
      const float abduct = run ? 1.3f : 1.25f;
      pose.local[kLShoulder + k] = RotX(-forward) * RotZ(-side * abduct);
      const float elbow = 0.15f + (p.elbow - 0.15f) * (run ? std::max(g.ratio, 0.3f) : 1.0f) +
                          0.25f * std::max(forward, 0.0f);
      pose.local[kLElbow + k] = RotY(-side * elbow);
    }
    track.frames[f] = pose;
  }
  return track;
}

}  // namespace motion_internal
}  // namespace smd
