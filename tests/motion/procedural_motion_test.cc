// Tests of the procedural motion library on smd's procedural body: every action validates,
// is deterministic, keeps to its joint limits and is smooth; walks and runs keep their
// feet planted and on the ground (physical metrics); body shape conditions the motion.
#include "core/motion/procedural_motion.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <map>
#include <memory>
#include <string>

#include <Eigen/Geometry>
#include <c10/core/Device.h>
#include <gtest/gtest.h>

#include "absl/strings/str_cat.h"
#include "core/body/body_forward.h"
#include "core/body/procedural_body.h"
#include "core/eval/physical_metrics.h"
#include "core/motion/foot_contact.h"
#include "core/motion/bvh.h"
#include "core/motion/bvh_retarget.h"
#include "core/motion/internal/clip_posing.h"
#include "core/motion/joint_mapping.h"
#include "core/motion/motion_descriptions.h"
#include "tests/motion/cmu_clips.h"
#include "tests/testing/shared_data.h"

namespace smd {
namespace {

struct Fixture {
  BodyModel body;
  std::unique_ptr<BodyModelTensors> tensors;
  FootVertexSets feet;
};

const Fixture& Shared() {
  static const Fixture* fixture = [] {
    auto* f = new Fixture;
    absl::StatusOr<BodyModel> body = BuildProceduralBody();
    EXPECT_TRUE(body.ok()) << body.status();
    f->body = *std::move(body);
    absl::StatusOr<BodyModelTensors> t =
        BodyModelTensors::Create(f->body, c10::Device(c10::kCPU));
    EXPECT_TRUE(t.ok()) << t.status();
    f->tensors = std::make_unique<BodyModelTensors>(*t);
    f->feet = FootVertices(f->body);
    return f;
  }();
  return *fixture;
}

// A shape with one named component set (the rest 0).
std::vector<float> ShapeWith(const BodyModel& body, const std::string& name, float value) {
  std::vector<float> shape(body.num_shape_components(), 0.0f);
  for (int c = 0; c < body.num_shape_components(); ++c) {
    if (body.shape_components[c].name == name) shape[c] = value;
  }
  return shape;
}

MotionClip Generate(const ProceduralClipSpec& spec) {
  absl::StatusOr<MotionClip> clip = GenerateProceduralClip(Shared().body, spec);
  EXPECT_TRUE(clip.ok()) << clip.status();
  return clip.ok() ? *std::move(clip) : MotionClip{};
}

PhysicalMetrics Metrics(const MotionClip& clip) {
  const Fixture& f = Shared();
  absl::StatusOr<RowMatrixXf> verts = motion_internal::PoseClipVertices(*f.tensors, clip);
  EXPECT_TRUE(verts.ok()) << verts.status();
  absl::StatusOr<PhysicalMetrics> m =
      ComputePhysicalMetrics(*verts, f.body.num_vertices(), {f.feet.left, f.feet.right});
  EXPECT_TRUE(m.ok()) << m.status();
  return m.ok() ? *m : PhysicalMetrics{};
}

Eigen::Quaternionf Quat(const MotionClip& clip, int f, int j) {
  const Eigen::Vector3f r = clip.joint_rotations.block<1, 3>(f, 3 * j).transpose();
  const float angle = r.norm();
  if (angle < 1e-9f) return Eigen::Quaternionf::Identity();
  return Eigen::Quaternionf(Eigen::AngleAxisf(angle, r / angle));
}

// Rotation angle (radians) between frames f and f + 1 of joint j.
float Step(const MotionClip& clip, int f, int j) {
  return Quat(clip, f, j).angularDistance(Quat(clip, f + 1, j));
}

TEST(ProceduralMotion, ActionNamesAndParsing) {
  ASSERT_EQ(ActionNames().size(), static_cast<size_t>(kNumActions));
  for (int a = 0; a < kNumActions; ++a) {
    absl::StatusOr<Action> parsed = ParseAction(ActionNames()[a]);
    ASSERT_TRUE(parsed.ok());
    EXPECT_EQ(static_cast<int>(*parsed), a);
  }
  EXPECT_FALSE(ParseAction("moonwalk").ok());
}

TEST(ProceduralMotion, RejectsBadSpecs) {
  ProceduralClipSpec spec = SampleProceduralSpec(Action::kWalk, {}, 1);
  spec.fps = 0;
  EXPECT_FALSE(GenerateProceduralClip(Shared().body, spec).ok());
  spec.fps = 20;
  spec.shape.assign(Shared().body.num_shape_components() + 1, 0.0f);
  EXPECT_FALSE(GenerateProceduralClip(Shared().body, spec).ok());
}

TEST(FootContact, FootVerticesAreLowAndMirrored) {
  const Fixture& f = Shared();
  ASSERT_GT(f.feet.left.size(), 20u);
  ASSERT_EQ(f.feet.left.size(), f.feet.right.size());
  for (int v : f.feet.left) {
    EXPECT_GT(f.body.v_template(v, 0), 0.0f);   // the left foot is at +X
    EXPECT_LT(f.body.v_template(v, 1), 0.06f);  // below half the ankle height
  }
}

class EveryAction : public ::testing::TestWithParam<int> {};

TEST_P(EveryAction, ValidDeterministicAndGrounded) {
  const Action action = static_cast<Action>(GetParam());
  const Fixture& fx = Shared();
  for (uint32_t seed : {1u, 2u, 3u}) {
    SCOPED_TRACE(absl::StrCat(ActionName(action), " seed ", seed));
    std::vector<float> shape = ShapeWith(fx.body, "stature", 0.5f * (static_cast<int>(seed) - 2));
    const ProceduralClipSpec spec = SampleProceduralSpec(action, shape, seed);
    const MotionClip clip = Generate(spec);
    ASSERT_TRUE(ValidateMotionClip(clip, 24).ok());
    EXPECT_EQ(clip.num_frames(), 80);
    EXPECT_EQ(clip.action, ActionName(action));
    EXPECT_GE(clip.captions.size(), 3u);

    const MotionClip again = Generate(spec);
    EXPECT_TRUE(clip.joint_rotations.cwiseEqual(again.joint_rotations).all());
    EXPECT_TRUE(clip.root_translation.cwiseEqual(again.root_translation).all());
    EXPECT_EQ(clip.captions, again.captions);

    // Root translation: no jump above 0.5 m per frame (10 m/s).
    for (int f = 0; f + 1 < clip.num_frames(); ++f) {
      EXPECT_LT((clip.root_translation.row(f + 1) - clip.root_translation.row(f)).norm(), 0.5f);
    }
    // The body stays on or above the ground: no frame's lowest vertex more than 5 mm
    // below it (grounding makes grounded frames exact up to float rounding).
    const PhysicalMetrics m = Metrics(clip);
    EXPECT_LT(m.max_penetration_mm, 6.0);
  }
}

// Where a clip is least smooth and how often it leaves its joint limits: the worst
// per-frame joint rotation (step) and the worst change between consecutive steps
// (accel), each with the joint and frame where it occurs. The root (joint 0) is left
// out of the smoothness measures: its heading turns with the path.
struct SmoothnessReport {
  float max_step = 0, max_accel = 0;
  int step_joint = -1, step_frame = -1, accel_joint = -1, accel_frame = -1;
  int limit_violations = 0;
  std::string first_violation;  // "joint J axis C frame F value X" or empty
  bool finite = true;
};

// The root's rotation (axis-angle) with its heading removed: its tilt expressed in the
// heading frame. The root carries the heading (a yaw about +Y, free) and the trunk tilt,
// and the raw axis-angle mixes the two: a 1.3 rad crawl pitch at heading pi shows as a Z
// component of ~1.3, far outside the root's +-0.6 roll range, although the tilt is a
// pitch. Swing-twist decomposition of the inverse, q^-1 = swing * twist(Y), gives
// q = twist^-1 * swing^-1, i.e. heading twist^-1 applied after tilt swing^-1; the tilt's
// axis is horizontal, so its Y component is 0 and X (pitch) and Z (roll) are checked.
Eigen::Vector3f RootTiltInHeadingFrame(const MotionClip& clip, int f) {
  const Eigen::Quaternionf q = Quat(clip, f, 0);
  const Eigen::Quaternionf inv = q.conjugate();
  Eigen::Quaternionf twist(inv.w(), 0, inv.y(), 0);
  // Undefined only for a half turn about a horizontal axis (upside down), then no yaw.
  if (twist.norm() < 1e-6f) twist = Eigen::Quaternionf::Identity();
  twist.normalize();
  const Eigen::AngleAxisf tilt(twist * q);
  return tilt.angle() * tilt.axis();
}

// The leg joints (hips, knees, ankles, feet), the rest of the body below the root, and
// every joint below the root.
const std::vector<int> kLegJoints = {1, 2, 4, 5, 7, 8, 10, 11};
std::vector<int> JointsExcept(const std::vector<int>& excluded) {
  std::vector<int> joints;
  for (int j = 1; j < 24; ++j) {
    if (std::find(excluded.begin(), excluded.end(), j) == excluded.end()) joints.push_back(j);
  }
  return joints;
}

// Smoothness over `joints` (limits are checked on every joint).
SmoothnessReport MeasureSmoothness(const MotionClip& clip, const std::vector<int>& joints) {
  SmoothnessReport r;
  const std::array<JointLimit, 24>& limits = ProceduralJointLimits();
  for (int f = 0; f < clip.num_frames(); ++f) {
    const Eigen::Vector3f root_tilt = RootTiltInHeadingFrame(clip, f);
    for (int j = 0; j < 24; ++j) {
      for (int c = 0; c < 3; ++c) {
        // The root's limits bound its tilt, not its heading (see RootTiltInHeadingFrame).
        const float x = j == 0 ? root_tilt(c) : clip.joint_rotations(f, 3 * j + c);
        if (!std::isfinite(x)) r.finite = false;
        if (x < limits[j].min(c) - 1e-4f || x > limits[j].max(c) + 1e-4f) {
          if (r.limit_violations++ == 0) {
            r.first_violation = absl::StrCat("joint ", j, " axis ", c, " frame ", f, " value ", x);
          }
        }
      }
    }
  }
  for (int j : joints) {
    for (int f = 0; f + 2 < clip.num_frames(); ++f) {
      const float a = Step(clip, f, j), b = Step(clip, f + 1, j);
      if (std::max(a, b) > r.max_step) {
        r.max_step = std::max(a, b);
        r.step_joint = j;
        r.step_frame = a > b ? f : f + 1;
      }
      if (std::abs(b - a) > r.max_accel) {
        r.max_accel = std::abs(b - a);
        r.accel_joint = j;
        r.accel_frame = f + 1;
      }
    }
  }
  return r;
}

// Smoothness at 20 fps. Per-frame rotation of a joint (step): at most 0.6 rad (12 rad/s,
// the peak of a fast kick or throw; a pop from a discontinuity is a larger jump at one
// frame). Change of that rotation between consecutive steps (accel, angular acceleration
// x dt^2): at most 0.3 rad, i.e. 120 rad/s^2; C1 curves sampled at 20 fps stay well below,
// a velocity discontinuity of a fast joint would not.
constexpr float kMaxStep = 0.6f, kMaxAccel = 0.3f;
// The legs of a walk or run are held to what real capture does instead: heel strike
// reverses the knee within a frame or two, so even captured gaits exceed 0.3. The 40
// CMU walks and runs in ../shared/data, retargeted to this body at 20 fps, reach leg steps
// of 0.29-0.62 rad and accels of 0.20-0.58 rad (GaitBoundsHoldForRealCapture checks that
// they pass these bounds). A pop from a discontinuity still shows as a larger jump.
constexpr float kMaxGaitLegStep = 0.65f, kMaxGaitLegAccel = 0.6f;

bool IsGait(Action action) { return action == Action::kWalk || action == Action::kRun; }

// Checks `clip` against the bounds above; `gait` applies the gait bounds to the legs.
void ExpectSmoothAndWithinLimits(const MotionClip& clip, bool gait) {
  const SmoothnessReport body = MeasureSmoothness(clip, gait ? JointsExcept(kLegJoints)
                                                             : JointsExcept({}));
  EXPECT_TRUE(body.finite);
  EXPECT_EQ(body.limit_violations, 0) << body.first_violation;
  EXPECT_LT(body.max_step, kMaxStep) << "joint " << body.step_joint << " frame " << body.step_frame;
  EXPECT_LT(body.max_accel, kMaxAccel) << "joint " << body.accel_joint << " frame " << body.accel_frame;
  if (gait) {
    const SmoothnessReport legs = MeasureSmoothness(clip, kLegJoints);
    EXPECT_LT(legs.max_step, kMaxGaitLegStep)
        << "joint " << legs.step_joint << " frame " << legs.step_frame;
    EXPECT_LT(legs.max_accel, kMaxGaitLegAccel)
        << "joint " << legs.accel_joint << " frame " << legs.accel_frame;
  }
}

// History of the gait legs (worst over seeds 1-3): walk 0.82 / 0.67 and run 0.83 / 0.70 at
// the knees, run also 0.19 rad past the ankle's -1.15 limit, until the pelvis height became
// a least-squares fit for smooth legs (core/motion/internal/pelvis_height.h), walking kept
// more knee flexion in stance and both gaits lifted the swing foot less: 0.64 / 0.52 and
// 0.59 / 0.54 now. On tight turns the outer swing foot cut the chord between its
// footprints and the hip adducted up to 0.19 rad past its limit; the swing foot now
// follows the path's curve (GaitsOnManySeeds checks 40 seeds of each).
TEST_P(EveryAction, WithinJointLimitsAndSmooth) {
  const Action action = static_cast<Action>(GetParam());
  const Fixture& fx = Shared();
  for (uint32_t seed : {1u, 2u, 3u}) {
    SCOPED_TRACE(absl::StrCat(ActionName(action), " seed ", seed));
    std::vector<float> shape = ShapeWith(fx.body, "stature", 0.5f * (static_cast<int>(seed) - 2));
    const MotionClip clip = Generate(SampleProceduralSpec(action, shape, seed));
    const SmoothnessReport r = MeasureSmoothness(clip, JointsExcept({}));
    std::printf("%s seed %u: step %.3f (joint %d frame %d) accel %.3f (joint %d frame %d) "
                "limit violations %d%s%s\n",
                ActionName(action).c_str(), seed, r.max_step, r.step_joint, r.step_frame,
                r.max_accel, r.accel_joint, r.accel_frame, r.limit_violations,
                r.limit_violations > 0 ? ", first " : "", r.first_violation.c_str());
    ExpectSmoothAndWithinLimits(clip, IsGait(action));
  }
}

TEST(ProceduralMotion, GaitBoundsHoldForRealCapture) {
  // The gait leg bounds above are no stricter than real people: every CMU walk and run of
  // both folders (bvh/ and bvh-mb/, testing::ListCmuClips) passes them on the legs. The
  // first and last 3 frames are left out (the clips blend in from their T-pose), and so
  // is bvh/09_10, a damaged capture (see bvh_retarget_test.cc). Walks off level ground,
  // measured from the BVH (below), are printed but not held to them.
  SMD_SHARED_FILE_OR_SKIP(tsv, "cmu-mocap/descriptions.tsv");
  SMD_SHARED_FILE_OR_SKIP(tsv_mb, "cmu-mocap/bvh-mb/descriptions.tsv");
  absl::StatusOr<std::vector<testing::CmuClip>> clips =
      testing::ListCmuClips(testing::SharedDataDirectory());
  ASSERT_TRUE(clips.ok()) << clips.status();
  const Fixture& fx = Shared();
  std::vector<JointMapping> mappings;
  for (const char* name : {"cmu_daz_to_smpl.json", "cmu_asf_to_smpl.json", "cmu_mb_to_smpl.json"}) {
    absl::StatusOr<JointMapping> m =
        ReadJointMapping(absl::StrCat(SMD_SOURCE_DIR, "/models/retarget/", name));
    ASSERT_TRUE(m.ok()) << m.status();
    mappings.push_back(*std::move(m));
  }
  std::map<std::string, int> checked;
  int off_level = 0;
  for (const testing::CmuClip& c : *clips) {
    const std::string action = ActionLabelFromDescription(c.description);
    if ((action != "walk" && action != "run") || (c.folder == "bvh" && c.stem == "09_10")) continue;
    absl::StatusOr<BvhMotion> bvh = ReadBvh(c.path);
    ASSERT_TRUE(bvh.ok()) << bvh.status();
    // The bounds are for gait on level ground, which is what the procedural walks and
    // runs are. A performer who spends most of the clip above its floor
    // (testing::MedianHeightAboveFloor, from the BVH: "walk on uneven terrain", stepping
    // up onto and down from raised blocks) lifts and drops the knee by a block's height
    // within a stride, which is not level gait; those clips are measured and printed,
    // not held to the level-gait bounds.
    const double above_floor = testing::MedianHeightAboveFloor(*bvh);
    const bool level = above_floor < testing::kOffTheFloor;
    absl::StatusOr<const JointMapping*> mapping = ChooseJointMapping(mappings, *bvh, fx.body);
    ASSERT_TRUE(mapping.ok()) << c.path << ": " << mapping.status();
    RetargetOptions options;
    options.fps = 20;
    options.drop_first_frame = testing::FirstFrameIsAddedRestPose(*bvh);  // as the CMU import tests
    // The performers' own legs: no grounding leg IK (it adds up to ~0.02 rad of accel).
    options.contact.lift_below_ground = false;
    absl::StatusOr<MotionClip> clip = RetargetBvh(*bvh, fx.body, **mapping, options);
    ASSERT_TRUE(clip.ok()) << c.path << ": " << clip.status();
    const int trim = 3, n = clip->num_frames() - 2 * trim;
    ASSERT_GT(n, 10) << c.path;
    MotionClip inner = *clip;
    inner.root_translation = RowMatrixXf(clip->root_translation.middleRows(trim, n));
    inner.joint_rotations = RowMatrixXf(clip->joint_rotations.middleRows(trim, n));
    const SmoothnessReport legs = MeasureSmoothness(inner, kLegJoints);
    std::printf("%s/%s (%s): legs step %.3f accel %.3f; %.3f hip heights above the floor%s\n",
                c.folder.c_str(), c.stem.c_str(), action.c_str(), legs.max_step, legs.max_accel,
                above_floor, level ? "" : " (not level ground: bounds not applied)");
    if (!level) {
      ++off_level;
      continue;
    }
    EXPECT_LT(legs.max_step, kMaxGaitLegStep) << c.path;
    EXPECT_LT(legs.max_accel, kMaxGaitLegAccel) << c.path;
    ++checked[c.folder];
  }
  EXPECT_GE(checked["bvh"], 35);
  EXPECT_GE(checked["bvh-mb"], 5);
  // Only the uneven-terrain walks are off level ground (03_01-03_02 in bvh/, 03_01-03_04
  // in bvh-mb/: 0.136-0.223 hip heights above their floor; every other walk and run
  // 0.018-0.085): a measure that exempted more would no longer test the bounds.
  EXPECT_LE(off_level, 6);
}

TEST(ProceduralMotion, GaitsOnManySeeds) {
  // Walks and runs over 40 seeds each (circles, turns, starts and stops, fast and slow,
  // short and tall bodies) keep the gait bounds and their joint limits. Before the swing
  // foot followed curved paths, 6 of the first 24 left the hip's adduction range; before
  // tight turns slowed the pace, 18 of these 80 exceeded the leg bounds (up to 0.77 rad).
  const Fixture& fx = Shared();
  for (Action action : {Action::kWalk, Action::kRun}) {
    for (uint32_t seed = 1; seed <= 40; ++seed) {
      SCOPED_TRACE(absl::StrCat(ActionName(action), " seed ", seed));
      const std::vector<float> shape =
          ShapeWith(fx.body, "stature", 0.5f * (static_cast<int>(seed % 7) - 3));
      ExpectSmoothAndWithinLimits(Generate(SampleProceduralSpec(action, shape, seed)), true);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Actions, EveryAction, ::testing::Range(0, kNumActions),
                         [](const ::testing::TestParamInfo<int>& info) {
                           return ActionNames()[info.param];
                         });

TEST(ProceduralMotion, StaticPoseMetricFloorIsZero) {
  // The metric's floor: a perfectly planted static body (zero pose on the ground) scores
  // exactly 0 skating, penetration and floating. The gait thresholds below are set a
  // few millimetres above this floor.
  const Fixture& fx = Shared();
  MotionClip clip;
  clip.fps = 20;
  clip.root_translation = RowMatrixXf::Zero(20, 3);
  clip.joint_rotations = RowMatrixXf::Zero(20, 72);
  const PhysicalMetrics m = Metrics(clip);
  EXPECT_LT(m.skating_mm, 1e-3);
  EXPECT_LT(m.penetration_mm, 1e-3);
  EXPECT_LT(m.floating_mm, 1.0);
  (void)fx;
}

// Thresholds for walks and runs (mm). The metric's floor on a planted static pose is 0
// (above). A planted IK foot itself does not move; what remains is vertices of the sole
// partially skinned to the shin, which shift as the knee bends, and the few frames at
// lift-off and touch-down where a vertex still within the 5 mm contact band moves with the
// foot. Measured on 5 bodies x 3 seeds: walk skating mean 0.6-0.8 mm/frame (max spikes
// 2-15 mm at single frames), run 1.0-2.2 mm (max 6-16 mm), penetration at most 4.7 mm
// (running flight frames, whose grounding correction is interpolated). A foot sliding at
// walking speed scores ~70 mm per frame, so the bounds below (mean skating 1.5 mm walk /
// 3 mm run, max 25 mm; penetration mean 0.5 mm, max 6 mm) still catch any real slide.
TEST(ProceduralMotion, WalkAndRunKeepFeetPlantedOnSeveralBodies) {
  const Fixture& fx = Shared();
  const std::vector<std::vector<float>> shapes = {
      {}, ShapeWith(fx.body, "stature", 2.0f), ShapeWith(fx.body, "stature", -2.0f),
      ShapeWith(fx.body, "mass", 2.5f), ShapeWith(fx.body, "leg_length", 1.5f)};
  for (Action action : {Action::kWalk, Action::kRun}) {
    for (size_t i = 0; i < shapes.size(); ++i) {
      for (uint32_t seed : {11u, 12u, 13u}) {
        SCOPED_TRACE(absl::StrCat(ActionName(action), " shape ", i, " seed ", seed));
        const MotionClip clip = Generate(SampleProceduralSpec(action, shapes[i], seed));
        const PhysicalMetrics m = Metrics(clip);
        std::printf("%s shape %zu seed %u: skating %.3f (max %.3f) pen %.3f (max %.3f) float %.3f (max %.3f) mm\n",
                    ActionName(action).c_str(), i, seed, m.skating_mm, m.max_skating_mm,
                    m.penetration_mm, m.max_penetration_mm, m.floating_mm, m.max_floating_mm);
        EXPECT_GT(m.contact_steps, 20);
        EXPECT_LT(m.skating_mm, action == Action::kWalk ? 1.5 : 3.0);
        EXPECT_LT(m.max_skating_mm, 25.0);
        EXPECT_LT(m.penetration_mm, 0.5);
        EXPECT_LT(m.max_penetration_mm, 6.0);
        if (action == Action::kWalk) {
          // One foot is always down: the lowest vertex is on the ground every frame.
          EXPECT_LT(m.floating_mm, 1.0);
          EXPECT_LT(m.max_floating_mm, 3.0);
        }
      }
    }
  }
}

// Vertices skinned mostly (weight > 0.5) to the given joints.
std::vector<int> VerticesOf(const BodyModel& body, std::initializer_list<int> joints) {
  std::vector<int> out;
  for (int v = 0; v < body.num_vertices(); ++v) {
    float w = 0;
    for (int j : joints) w += body.weights(v, j);
    if (w > 0.5f) out.push_back(v);
  }
  return out;
}

// Lowest height (metres) of `vertices` in frame f of posed vertices [F, N * 3].
float LowestOf(const RowMatrixXf& verts, int f, const std::vector<int>& vertices) {
  float lowest = 1e9f;
  for (int v : vertices) lowest = std::min(lowest, verts(f, 3 * v + 1));
  return lowest;
}

TEST(ProceduralMotion, CrawlPutsHandsAndKneesOnTheGround) {
  // SMPL joints: wrists 20/21 and hands 22/23; knees 4/5 (the shins, whose lowest
  // vertices are the fronts of the knees). Every hand and knee must touch the ground
  // (lowest vertex within 5 mm at some frame), be within 1 cm of it in at least 15% of
  // the frames, and never be more than 6 mm below it. Before the fix the toes were the
  // lowest point and hands and knees never came within 3 cm. Each limb is in stance 70%
  // of a cycle, but its stroke arc (the limb swinging about the hip or shoulder) lifts
  // it 1-2 cm at the ends of the stroke, so it is within 1 cm in only 22-30% of frames.
  const Fixture& fx = Shared();
  const std::vector<int> limbs[4] = {
      VerticesOf(fx.body, {20, 22}), VerticesOf(fx.body, {21, 23}),
      VerticesOf(fx.body, {4}), VerticesOf(fx.body, {5})};
  const char* names[4] = {"left hand", "right hand", "left knee", "right knee"};
  for (uint32_t seed : {1u, 2u, 3u}) {
    std::vector<float> shape = ShapeWith(fx.body, "stature", 0.5f * (static_cast<int>(seed) - 2));
    const MotionClip clip = Generate(SampleProceduralSpec(Action::kCrawl, shape, seed));
    absl::StatusOr<RowMatrixXf> verts = motion_internal::PoseClipVertices(*fx.tensors, clip);
    ASSERT_TRUE(verts.ok()) << verts.status();
    for (int l = 0; l < 4; ++l) {
      SCOPED_TRACE(absl::StrCat("crawl seed ", seed, " ", names[l]));
      ASSERT_FALSE(limbs[l].empty());
      int touching = 0;
      float lowest = 1e9f;
      for (int f = 0; f < clip.num_frames(); ++f) {
        const float y = LowestOf(*verts, f, limbs[l]);
        lowest = std::min(lowest, y);
        if (y < 0.01f) ++touching;
      }
      std::printf("crawl seed %u %s: within 1 cm in %d of %d frames, lowest %.4f m\n", seed,
                  names[l], touching, clip.num_frames(), lowest);
      EXPECT_LT(lowest, 0.005f);
      EXPECT_GE(touching, 0.15f * clip.num_frames());
      EXPECT_GT(lowest, -0.006f);
    }
  }
}

// Mean horizontal root speed (m/s) and mean peak root height above its start (m).
float MeanSpeed(const MotionClip& clip) {
  const int n = clip.num_frames();
  Eigen::Vector3f d = (clip.root_translation.row(n - 1) - clip.root_translation.row(0)).transpose();
  d.y() = 0;
  float path = 0;
  for (int f = 0; f + 1 < n; ++f) {
    Eigen::Vector3f s = (clip.root_translation.row(f + 1) - clip.root_translation.row(f)).transpose();
    s.y() = 0;
    path += s.norm();
  }
  return path / clip.seconds();
}

TEST(ProceduralMotion, TallerBodiesWalkFasterWithLongerStrides) {
  const Fixture& fx = Shared();
  for (uint32_t seed : {5u, 6u, 7u}) {
    ProceduralClipSpec tall = SampleProceduralSpec(Action::kWalk, ShapeWith(fx.body, "stature", 2.0f), seed);
    ProceduralClipSpec small = SampleProceduralSpec(Action::kWalk, ShapeWith(fx.body, "stature", -2.0f), seed);
    for (ProceduralClipSpec* s : {&tall, &small}) {
      s->variation->start_from_rest = false;
      s->variation->stop_at_end = false;
    }
    const float v_tall = MeanSpeed(Generate(tall));
    const float v_small = MeanSpeed(Generate(small));
    EXPECT_GT(v_tall, 1.08f * v_small) << "seed " << seed;
  }
}

TEST(ProceduralMotion, HeavierBodiesJumpLowerAndWalkSlower) {
  const Fixture& fx = Shared();
  for (uint32_t seed : {5u, 6u}) {
    ProceduralClipSpec light = SampleProceduralSpec(Action::kJump, ShapeWith(fx.body, "mass", -1.5f), seed);
    ProceduralClipSpec heavy = SampleProceduralSpec(Action::kJump, ShapeWith(fx.body, "mass", 3.0f), seed);
    const auto apex = [](const MotionClip& c) {
      return c.root_translation.col(1).maxCoeff() - c.root_translation(0, 1);
    };
    const float h_light = apex(Generate(light));
    const float h_heavy = apex(Generate(heavy));
    EXPECT_GT(h_light, 1.2f * h_heavy) << "seed " << seed;
    EXPECT_GT(h_heavy, 0.02f);
    light.action = heavy.action = Action::kWalk;
    light.variation = heavy.variation = SampleVariation(Action::kWalk, seed);
    EXPECT_GT(MeanSpeed(Generate(light)), MeanSpeed(Generate(heavy)));
  }
}

TEST(ProceduralMotion, WalkTurnsAsRequested) {
  ProceduralClipSpec spec = SampleProceduralSpec(Action::kWalk, {}, 3);
  spec.variation->initial_heading = 0;
  spec.variation->turn = 1.5f;  // left: towards +X from +Z
  spec.variation->turn_start = 0.1f;
  spec.variation->turn_end = 0.6f;
  spec.variation->start_from_rest = spec.variation->stop_at_end = false;
  const MotionClip clip = Generate(spec);
  const int n = clip.num_frames();
  EXPECT_GT(clip.root_translation(n - 1, 0) - clip.root_translation(0, 0), 0.5f);
}

TEST(ProceduralMotion, TightCirclesSlowTheWalkAndItsCaptions) {
  // A fast walk asked to circle 6 rad in 4 s would need ~0.5 g sideways at the turn's
  // peak; it slows to 0.3 g, and its captions describe the slower pace.
  ProceduralClipSpec spec = SampleProceduralSpec(Action::kWalk, {}, 3);
  spec.variation->speed = 1.5f;
  spec.variation->start_from_rest = spec.variation->stop_at_end = false;
  ProceduralClipSpec circle = spec;
  circle.variation->turn = 6.0f;
  circle.variation->turn_start = 0.0f;
  circle.variation->turn_end = 1.0f;
  const float straight_speed = MeanSpeed(Generate(spec));
  const MotionClip clip = Generate(circle);
  EXPECT_LT(MeanSpeed(clip), 0.75f * straight_speed);
  for (const std::string& c : clip.captions) {
    for (const char* fast : {"quickly", "briskly", "strides"}) {
      EXPECT_EQ(c.find(fast), std::string::npos) << c;
    }
  }
}

TEST(ProceduralMotion, KickCaptionsCountTheKicksThatFit) {
  // Each kick takes at least 1.5 s, so a 4 s clip asked for three kicks does two, and
  // its captions must say two, never three.
  ProceduralClipSpec spec = SampleProceduralSpec(Action::kKick, {}, 3);
  spec.variation->repetitions = 3;
  const MotionClip clip = Generate(spec);
  bool says_two = false;
  for (const std::string& c : clip.captions) {
    EXPECT_EQ(c.find("three"), std::string::npos) << c;
    if (c.find("twice") != std::string::npos || c.find("two kicks") != std::string::npos) {
      says_two = true;
    }
  }
  // Not every caption names a count; sample seeds until one does.
  for (uint32_t seed = 4; !says_two && seed < 40; ++seed) {
    spec.seed = seed;
    for (const std::string& c : Generate(spec).captions) {
      EXPECT_EQ(c.find("three"), std::string::npos) << c;
      if (c.find("twice") != std::string::npos || c.find("two kicks") != std::string::npos) {
        says_two = true;
      }
    }
  }
  EXPECT_TRUE(says_two);
}

// Generation throughput is measured by bench/data_bench.cc, not here: tests assert no
// timings (they flake on loaded machines). This checks what a batch of clips of every
// action, seed and body must hold: each generates, has its frames and is within limits.
TEST(ProceduralMotion, GeneratesABatchOfMixedClips) {
  const Fixture& fx = Shared();
  for (int i = 0; i < 20; ++i) {
    const Action action = static_cast<Action>(i % kNumActions);
    SCOPED_TRACE(absl::StrCat(ActionName(action), " clip ", i));
    const MotionClip clip = Generate(
        SampleProceduralSpec(action, ShapeWith(fx.body, "mass", 0.1f * i), 100 + i));
    ASSERT_TRUE(ValidateMotionClip(clip, 24).ok());
    EXPECT_EQ(clip.num_frames(), 80);
    EXPECT_TRUE(MeasureSmoothness(clip, JointsExcept({})).finite);
  }
}

}  // namespace
}  // namespace smd
