#include "core/motion/procedural_motion.h"

#include <cmath>
#include <random>

#include <c10/core/Device.h>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "core/body/body_forward.h"
#include "core/motion/captions.h"
#include "core/motion/internal/clip_posing.h"
#include "core/motion/internal/curves.h"
#include "core/motion/internal/pose_track.h"
#include "core/motion/internal/subject.h"
#include "core/util/status_macros.h"

namespace smd {
namespace {

using motion_internal::kPi;

// Limits of the centre and left joints (radians, axis-angle components); the right side
// is mirrored ((x, y, z) -> (x, -y, -z)). See ProceduralJointLimits() for the choices.
struct LimitRow {
  int joint;
  float min_x, max_x, min_y, max_y, min_z, max_z;
};
constexpr LimitRow kLimitRows[] = {
    {0, -1.75f, 1.60f, -3.1416f, 3.1416f, -0.60f, 0.60f},  // root: crawl pitches to 1.45 rad
    {1, -2.10f, 0.80f, -0.80f, 0.80f, -0.60f, 1.00f},      // left_hip: flexion to 120 deg
    {3, -0.40f, 0.70f, -0.60f, 0.60f, -0.45f, 0.45f},      // spine1
    {4, -0.02f, 2.45f, -0.02f, 0.02f, -0.02f, 0.02f},      // left_knee: a +X hinge
    {6, -0.40f, 0.70f, -0.60f, 0.60f, -0.45f, 0.45f},      // spine2
    {7, -1.15f, 0.90f, -0.70f, 0.70f, -0.60f, 0.60f},      // left_ankle: toe-off 62 deg
    {9, -0.40f, 0.70f, -0.60f, 0.60f, -0.45f, 0.45f},      // spine3
    {10, -0.70f, 0.40f, -0.10f, 0.10f, -0.10f, 0.10f},     // left_foot (toes)
    {12, -0.70f, 0.60f, -0.60f, 0.60f, -0.40f, 0.40f},     // neck
    {13, -0.30f, 0.30f, -0.40f, 0.40f, -0.40f, 0.60f},     // left_collar
    {15, -0.70f, 0.60f, -0.60f, 0.60f, -0.40f, 0.40f},     // head
    {16, -2.00f, 2.00f, -1.90f, 1.20f, -1.70f, 1.70f},     // left_shoulder: overhead
    {18, -0.30f, 0.30f, -2.40f, 0.02f, -0.30f, 0.30f},     // left_elbow: -Y hinge
    {20, -0.90f, 0.90f, -0.90f, 0.90f, -0.90f, 0.90f},     // left_wrist
    {22, -0.40f, 0.40f, -0.40f, 0.40f, -0.40f, 0.40f},     // left_hand
};

std::array<JointLimit, 24> MakeLimits() {
  std::array<JointLimit, 24> limits;
  const std::array<int, kSmplNumJoints>& mirror = SmplJointMirror();
  for (const LimitRow& r : kLimitRows) {
    limits[r.joint] = JointLimit{{r.min_x, r.min_y, r.min_z}, {r.max_x, r.max_y, r.max_z}};
    limits[mirror[r.joint]] =
        JointLimit{{r.min_x, -r.max_y, -r.max_z}, {r.max_x, -r.min_y, -r.min_z}};
  }
  return limits;
}

// Uniform draws from mt19937's 32-bit output only (std:: distributions differ between
// standard libraries, which would break cross-platform determinism).
class Draw {
 public:
  explicit Draw(uint32_t seed) : rng_(seed) {}
  float Uniform(float a, float b) {
    return a + (b - a) * static_cast<float>(rng_() >> 8) * (1.0f / 16777216.0f);
  }
  bool Chance(float p) { return Uniform(0.0f, 1.0f) < p; }
  int Int(int a, int b) { return a + static_cast<int>(rng_() % static_cast<uint32_t>(b - a + 1)); }
  float Sign() { return Chance(0.5f) ? 1.0f : -1.0f; }

 private:
  std::mt19937 rng_;
};

void SamplePath(Draw* d, MotionVariation* v, float circle_chance) {
  const float r = d->Uniform(0.0f, 1.0f);
  if (r < 0.4f) return;  // straight
  if (r < 1.0f - circle_chance) {
    v->turn = d->Sign() * d->Uniform(0.6f, 1.9f);
    v->turn_start = d->Uniform(0.1f, 0.45f);
    v->turn_end = std::min(0.95f, v->turn_start + d->Uniform(0.25f, 0.5f));
  } else {
    v->turn = d->Sign() * d->Uniform(4.5f, 6.8f);
    v->turn_start = 0.0f;
    v->turn_end = 1.0f;
  }
}

}  // namespace

const std::vector<std::string>& ActionNames() {
  static const std::vector<std::string>* names = new std::vector<std::string>{
      "walk", "run", "jump", "sit_down_stand_up", "stretch", "throw", "kick", "wave",
      "crawl", "jumping_jacks"};
  return *names;
}

const std::string& ActionName(Action action) {
  return ActionNames()[static_cast<int>(action)];
}

absl::StatusOr<Action> ParseAction(absl::string_view name) {
  for (int a = 0; a < kNumActions; ++a) {
    if (ActionNames()[a] == name) return static_cast<Action>(a);
  }
  return absl::InvalidArgumentError(absl::StrCat("unknown action '", name, "'; expected one of ",
                                                 absl::StrJoin(ActionNames(), ", ")));
}

const std::array<JointLimit, 24>& ProceduralJointLimits() {
  static const std::array<JointLimit, 24> limits = MakeLimits();
  return limits;
}

MotionVariation SampleVariation(Action action, uint32_t seed) {
  // Mix the action into the seed so that equal seeds of different actions differ.
  Draw d(seed * 2654435761u + 97u * static_cast<uint32_t>(action) + 1u);
  MotionVariation v;
  v.speed = d.Uniform(0.7f, 1.3f);
  v.amplitude = d.Uniform(0.7f, 1.3f);
  v.initial_heading = d.Uniform(-kPi, kPi);
  v.phase = d.Uniform(0.0f, 1.0f);
  v.side = d.Chance(0.75f) ? Side::kRight : Side::kLeft;
  switch (action) {
    case Action::kWalk:
    case Action::kRun:
      v.speed = action == Action::kWalk ? d.Uniform(0.45f, 1.5f) : d.Uniform(0.6f, 1.6f);
      SamplePath(&d, &v, 0.25f);
      v.start_from_rest = d.Chance(0.3f);
      v.stop_at_end = d.Chance(0.3f);
      break;
    case Action::kCrawl:
      if (d.Chance(0.35f)) {
        v.turn = d.Sign() * d.Uniform(0.5f, 1.3f);
        v.turn_start = d.Uniform(0.1f, 0.4f);
        v.turn_end = v.turn_start + d.Uniform(0.3f, 0.5f);
      }
      break;
    case Action::kJump:
      v.repetitions = d.Int(1, 3);
      v.travel = d.Chance(0.5f) ? 0.0f : d.Uniform(0.2f, 0.6f);
      break;
    case Action::kSitDownStandUp:
      v.return_to_start = d.Chance(0.85f);
      break;
    case Action::kStretch:
      v.repetitions = d.Int(1, 2);
      break;
    case Action::kThrow:
      v.side = d.Chance(0.8f) ? Side::kRight : Side::kLeft;
      v.repetitions = d.Int(1, 2);
      break;
    case Action::kKick:
      v.side = d.Chance(0.7f) ? Side::kRight : Side::kLeft;
      v.repetitions = d.Int(1, 3);
      break;
    case Action::kWave:
      v.both_sides = d.Chance(0.15f);
      v.repetitions = d.Int(2, 5);
      break;
    case Action::kJumpingJacks:
      v.repetitions = d.Int(2, 4);
      break;
  }
  return v;
}

ProceduralClipSpec SampleProceduralSpec(Action action, const std::vector<float>& shape,
                                        uint32_t seed) {
  ProceduralClipSpec spec;
  spec.action = action;
  spec.shape = shape;
  spec.seed = seed;
  spec.variation = SampleVariation(action, seed);
  return spec;
}

absl::StatusOr<MotionClip> GenerateProceduralClip(const BodyModel& body,
                                                  const ProceduralClipSpec& spec) {
  if (!(spec.fps > 0 && spec.fps <= 240)) {
    return absl::InvalidArgumentError(absl::StrCat("procedural clip: fps ", spec.fps,
                                                   " is not in (0, 240]"));
  }
  const double frames_d = spec.num_frames > 0 ? spec.num_frames
                                              : std::round(spec.duration_seconds * spec.fps);
  if (!(frames_d >= 1 && frames_d <= 100000)) {
    return absl::InvalidArgumentError(absl::StrCat("procedural clip: ", frames_d,
                                                   " frames is not in [1, 100000]"));
  }
  SMD_ASSIGN_OR_RETURN(const motion_internal::Subject subject,
                       motion_internal::MakeSubject(body, spec.shape));
  const MotionVariation variation =
      spec.variation.has_value() ? *spec.variation : SampleVariation(spec.action, spec.seed);
  const motion_internal::GeneratorInput in{&subject, variation, static_cast<int>(frames_d),
                                           static_cast<float>(spec.fps)};
  motion_internal::PoseTrack track;
  switch (spec.action) {
    case Action::kWalk: track = motion_internal::GenerateLocomotion(in, /*run=*/false); break;
    case Action::kRun: track = motion_internal::GenerateLocomotion(in, /*run=*/true); break;
    case Action::kJump: track = motion_internal::GenerateJump(in); break;
    case Action::kSitDownStandUp: track = motion_internal::GenerateSit(in); break;
    case Action::kStretch: track = motion_internal::GenerateStretch(in); break;
    case Action::kThrow: track = motion_internal::GenerateThrow(in); break;
    case Action::kKick: track = motion_internal::GenerateKick(in); break;
    case Action::kWave: track = motion_internal::GenerateWave(in); break;
    case Action::kCrawl: track = motion_internal::GenerateCrawl(in); break;
    case Action::kJumpingJacks: track = motion_internal::GenerateJumpingJacks(in); break;
  }

  MotionClip clip;
  clip.id = absl::StrCat("procedural/", ActionName(spec.action), "/", spec.seed);
  clip.subject = spec.subject.empty() ? "procedural" : spec.subject;
  clip.body_model_id = body.id;
  clip.fps = spec.fps;
  clip.shape = spec.shape;
  clip.action = ActionName(spec.action);
  const int frames = in.frames;
  clip.root_translation.resize(frames, 3);
  clip.joint_rotations.resize(frames, 3 * motion_internal::kJ);
  // The generators aim inside the joint limits; clamping keeps the promise where an
  // extreme variation still leaves them: over seeds 1-200 of walk and run (400 clips),
  // one did, in its last frame, by 0.15 rad at the ankle at toe-off (run seed 83).
  // Grounding below runs after it, so a clamped foot still meets the ground. The root is
  // not clamped: its limits bound the tilt, its heading is free.
  const std::array<JointLimit, 24>& limits = ProceduralJointLimits();
  for (int f = 0; f < frames; ++f) {
    const motion_internal::FramePose& pose = track.frames[f];
    // Forward places joint 0 at its shaped rest position plus the translation.
    clip.root_translation.row(f) = (pose.pelvis - subject.rest[0]).transpose();
    for (int j = 0; j < motion_internal::kJ; ++j) {
      Eigen::Vector3f r = motion_internal::ToAxisAngle(pose.local[j]);
      if (j > 0) r = r.cwiseMax(limits[j].min).cwiseMin(limits[j].max);
      clip.joint_rotations.block<1, 3>(f, 3 * j) = r.transpose();
    }
  }
  SMD_ASSIGN_OR_RETURN(const BodyModelTensors tensors,
                       BodyModelTensors::Create(body, c10::Device(c10::kCPU)));
  SMD_RETURN_IF_ERROR(motion_internal::GroundClip(tensors, track.grounded, &clip));

  CaptionFacts facts;
  facts.action = spec.action;
  facts.variation = variation;
  if (track.repetitions > 0) facts.variation.repetitions = track.repetitions;
  if (track.speed > 0) facts.variation.speed = track.speed;
  facts.duration_seconds = clip.seconds();
  facts.sex = subject.has_sex_component ? subject.sex : 0.0f;
  facts.has_sex = subject.has_sex_component;
  clip.captions = GenerateCaptions(facts, spec.seed, /*count=*/4);
  SMD_RETURN_IF_ERROR(ValidateMotionClip(clip, motion_internal::kJ));
  return clip;
}

}  // namespace smd
