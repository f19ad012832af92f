// smd's procedural motion library: kinematic, seeded motions of ten action classes on a
// 24-joint SMPL-layout body (the procedural body, or any BodyModel with SMPL's
// skeleton), with planted feet, continuous variation and body-shape-dependent dynamics,
// plus captions and the action label. The dataset builder's default source.
//
//   SMD_ASSIGN_OR_RETURN(BodyModel body, BuildProceduralBody());
//   ProceduralClipSpec spec = SampleProceduralSpec(Action::kWalk, shape, /*seed=*/17);
//   SMD_ASSIGN_OR_RETURN(MotionClip clip, GenerateProceduralClip(body, spec));
//   // clip.action == "walk"; clip.captions.size() >= 3; 20 fps, 4 s
//
// How motions are built: per frame, the root's path and heading, then per joint a local
// rotation (SMPL layout: joint 0 the global orientation, the others relative to their
// parent), with legs in ground contact solved by analytic two-bone IK so that a stance
// foot does not move; the clip is then posed (batched LBS on the CPU) and shifted
// vertically so that its lowest vertex touches y = 0 in the frames where the body is
// meant to be on the ground. Dynamics follow the subject: its rest skeleton is regressed
// from the shaped template, walking and running speeds scale with sqrt(g * leg length)
// (equal Froude number), stride with leg length, and bodies heavier than their size
// predicts move slower, with smaller amplitude and lower jumps.
//
// Determinism: the same spec and body give bitwise-identical clips (fixed-order float
// arithmetic, mt19937 bits only, no threads in the generators).
#ifndef SMD_CORE_MOTION_PROCEDURAL_MOTION_H_
#define SMD_CORE_MOTION_PROCEDURAL_MOTION_H_

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/body/body_model.h"
#include "core/body/poses.h"
#include "core/motion/motion_clip.h"

namespace smd {

enum class Action {
  kWalk, kRun, kJump, kSitDownStandUp, kStretch, kThrow, kKick, kWave, kCrawl, kJumpingJacks
};
inline constexpr int kNumActions = 10;

// The action ids in enum order: "walk", "run", "jump", "sit_down_stand_up", "stretch",
// "throw", "kick", "wave", "crawl", "jumping_jacks". These are MotionClip::action.
const std::vector<std::string>& ActionNames();
const std::string& ActionName(Action action);
// INVALID_ARGUMENT listing the valid names if `name` is not one of them.
absl::StatusOr<Action> ParseAction(absl::string_view name);

enum class Side { kLeft, kRight };

// Continuous, body-independent variation of one clip (dimensionless or in radians);
// the subject's body turns these into metres and seconds.
struct MotionVariation {
  // Relative pace, 1 = the action's typical pace (walk: Froude number 0.22, run: 1.0).
  // Walks use [0.45, 1.5], runs [0.6, 1.6]; other actions scale their timing by it.
  float speed = 1.0f;
  float amplitude = 1.0f;  // relative range of motion (arm swing, crouch depth), [0.6, 1.4]
  float initial_heading = 0;  // radians about +Y; 0 faces +Z
  // Heading change (radians, positive = to the subject's left) spread over
  // [turn_start, turn_end] x clip duration. |turn| > 4 rad with a full-clip span is a circle.
  float turn = 0;
  float turn_start = 0.3f, turn_end = 0.8f;
  int repetitions = 1;        // jumps, kicks, throws, waves, stretches, jacks
  Side side = Side::kRight;   // the arm or leg used (throw, wave, kick)
  bool both_sides = false;    // wave with both hands
  bool start_from_rest = false;  // locomotion accelerates from standing
  bool stop_at_end = false;      // locomotion decelerates to standing
  float travel = 0;  // metres per jump forward (jump); 0 = in place
  bool return_to_start = true;  // sit: stands back up
  float phase = 0;   // [0, 1): where in its cycle a locomotion clip begins
};

struct ProceduralClipSpec {
  Action action = Action::kWalk;
  std::vector<float> shape;  // [S'] shape coefficients (S' <= the body's S); empty = mean
  double fps = 20;
  double duration_seconds = 4;  // used when num_frames == 0
  int num_frames = 0;
  uint32_t seed = 0;  // captions, and the variation when `variation` is unset
  std::optional<MotionVariation> variation;  // unset: SampleVariation(action, seed)
  std::string subject;  // MotionClip::subject; empty gives "procedural"
};

// Draws a variation for `action`, deterministic per seed on every platform: speeds,
// turns (straight, curving left or right, circles for locomotion), amplitudes,
// repetitions, handedness, starts from standing and stops.
MotionVariation SampleVariation(Action action, uint32_t seed);

// A spec with the variation drawn by SampleVariation, fps 20 and 4 seconds.
ProceduralClipSpec SampleProceduralSpec(Action action, const std::vector<float>& shape,
                                        uint32_t seed);

// Generates the clip: fps, shape, per-frame root translation and joint rotations,
// action label, id "procedural/<action>/<seed>", subject, body model id and at least 3
// captions consistent with the variation. On success the clip passes
// ValidateMotionClip(clip, 24) and its rotations are within ProceduralJointLimits().
// INVALID_ARGUMENT if the body does not have SMPL's 24 joints, the shape is longer than
// the body's shape space, fps is not in (0, 240], or the frame count is not in
// [1, 100000] (num_frames, or duration_seconds x fps rounded).
absl::StatusOr<MotionClip> GenerateProceduralClip(const BodyModel& body,
                                                  const ProceduralClipSpec& spec);

// The joint ranges the generators keep to, radians per axis-angle component (joint 0's
// yaw is free). Wider than SmplJointLimits() where the actions need it (arms overhead,
// deep hip flexion for sitting and crawling, knees to 2.4 rad), with the same one-way
// hinges: knees +X only, left elbow -Y only, right elbow +Y only.
const std::array<JointLimit, 24>& ProceduralJointLimits();

}  // namespace smd

#endif  // SMD_CORE_MOTION_PROCEDURAL_MOTION_H_
