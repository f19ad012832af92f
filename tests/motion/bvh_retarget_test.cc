#include "core/motion/bvh_retarget.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <torch/torch.h>

#include "absl/strings/str_cat.h"
#include "core/body/makehuman_import.h"
#include "core/body/poses.h"
#include "core/body/procedural_body.h"
#include "core/motion/clip_grounding.h"
#include "core/motion/joint_mapping.h"
#include "core/motion/motion_descriptions.h"
#include "core/util/status_macros.h"
#include "tests/motion/cmu_clips.h"
#include "tests/testing/shared_data.h"
#include "tests/testing/tiny_smpl_body.h"

namespace smd {
namespace {

using ::testing::HasSubstr;

std::string MappingPath(const std::string& name) {
  const char* source = std::getenv("SMD_SOURCE_DIR");
  return absl::StrCat(source != nullptr ? source : SMD_SOURCE_DIR, "/models/retarget/", name);
}

using ::smd::testing::TinySmplBody;

// A minimal Daz-style skeleton (the names cmu_daz_to_smpl.json maps), in centimetres,
// with `frames` frame lines.
std::string DazBvh(const std::vector<std::string>& frames) {
  std::string text =
      "HIERARCHY\nROOT hip\n{\n OFFSET 0 0 0\n"
      " CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n";
  auto chain = [&](const std::vector<std::pair<std::string, std::string>>& joints) {
    std::string s;
    for (const auto& [name, offset] : joints) {
      s += absl::StrCat(" JOINT ", name, "\n {\n OFFSET ", offset,
                        "\n CHANNELS 3 Zrotation Xrotation Yrotation\n");
    }
    s += " End Site\n {\n OFFSET 0 -5 5\n }\n";
    for (size_t i = 0; i < joints.size(); ++i) s += " }\n";
    return s;
  };
  text += " JOINT abdomen\n {\n OFFSET 0 10 0\n CHANNELS 3 Zrotation Xrotation Yrotation\n";
  text += "  JOINT chest\n  {\n  OFFSET 0 12 0\n  CHANNELS 3 Zrotation Xrotation Yrotation\n";
  text += chain({{"neck", "0 22 0"}, {"head", "0 8 0"}});
  text += chain({{"lCollar", "3 18 0"}, {"lShldr", "9 0 0"}, {"lForeArm", "28 0 0"},
                 {"lHand", "24 0 0"}});
  text += chain({{"rCollar", "-3 18 0"}, {"rShldr", "-9 0 0"}, {"rForeArm", "-28 0 0"},
                 {"rHand", "-24 0 0"}});
  text += "  }\n }\n";
  text += chain({{"lThigh", "9 -5 0"}, {"lShin", "0 -40 0"}, {"lFoot", "0 -42 0"}});
  text += chain({{"rThigh", "-9 -5 0"}, {"rShin", "0 -40 0"}, {"rFoot", "0 -42 0"}});
  text += "}\nMOTION\n";
  text += absl::StrCat("Frames: ", frames.size(), "\nFrame Time: 0.05\n");
  for (const std::string& f : frames) text += f + "\n";
  return text;
}

constexpr int kDazChannels = 6 + 3 * 18;  // the root and 18 rotating joints

// A frame line: the root at (x, 90, 0), every rotation zero except `joint`'s `channel`
// set to `degrees`.
std::string DazFrame(const BvhMotion& skeleton, const std::string& joint, BvhChannel channel,
                     double degrees, double x = 0) {
  std::vector<double> values(kDazChannels, 0.0);
  values[0] = x;
  values[1] = 90;
  if (!joint.empty()) {
    const BvhJoint& j = skeleton.joints[skeleton.FindJoint(joint)];
    for (size_t c = 0; c < j.channels.size(); ++c) {
      if (j.channels[c] == channel) values[j.first_channel + c] = degrees;
    }
  }
  std::string line;
  for (double v : values) absl::StrAppend(&line, v, " ");
  return line;
}

std::string ZeroFrame(const BvhMotion& skeleton, double x = 0) {
  return DazFrame(skeleton, "", BvhChannel::kXrotation, 0, x);
}

BvhMotion DazSkeleton() {
  std::string zeros;
  for (int i = 0; i < kDazChannels; ++i) zeros += "0 ";
  absl::StatusOr<BvhMotion> m = ParseBvh(DazBvh({zeros}), "skeleton.bvh");
  EXPECT_TRUE(m.ok()) << m.status();
  return *m;
}

absl::StatusOr<MotionClip> RetargetText(const std::string& text, const BodyModel& body,
                                        RetargetOptions options = {}) {
  SMD_ASSIGN_OR_RETURN(BvhMotion bvh, ParseBvh(text, "synthetic.bvh"));
  SMD_ASSIGN_OR_RETURN(JointMapping mapping, ReadJointMapping(MappingPath("cmu_daz_to_smpl.json")));
  options.fps = 0;  // keep the frames as written
  return RetargetBvh(bvh, body, mapping, options);
}

Eigen::Vector3f JointRotation(const MotionClip& clip, int frame, int joint) {
  return clip.joint_rotations.block<1, 3>(frame, 3 * joint).transpose();
}

int SmplIndex(const std::string& name) {
  const auto& names = SmplJointNames();
  for (int j = 0; j < kSmplNumJoints; ++j) {
    if (name == names[j]) return j;
  }
  return -1;
}

TEST(BvhRetarget, TPoseFrameGivesZeroRotations) {
  const BvhMotion skeleton = DazSkeleton();
  absl::StatusOr<MotionClip> clip =
      RetargetText(DazBvh({ZeroFrame(skeleton), ZeroFrame(skeleton)}),
                   TinySmplBody());
  ASSERT_TRUE(clip.ok()) << clip.status();
  EXPECT_EQ(clip->num_frames(), 2);
  EXPECT_EQ(clip->num_joints(), kSmplNumJoints);
  EXPECT_LT(clip->joint_rotations.cwiseAbs().maxCoeff(), 1e-6);
}

TEST(BvhRetarget, NinetyDegreesOnOneSourceJointRotatesItsTargetJoint) {
  const BvhMotion skeleton = DazSkeleton();
  const BodyModel body = TinySmplBody();
  struct Case {
    std::string source;
    BvhChannel channel;
    std::string target;
    Eigen::Vector3f axis;
  };
  const std::vector<Case> cases = {
      {"lForeArm", BvhChannel::kZrotation, "left_elbow", {0, 0, 1}},
      {"rShin", BvhChannel::kXrotation, "right_knee", {1, 0, 0}},
      {"abdomen", BvhChannel::kYrotation, "spine1", {0, 1, 0}},
      {"hip", BvhChannel::kXrotation, "pelvis", {1, 0, 0}}};
  for (const Case& c : cases) {
    const Eigen::Vector3f axis = c.axis;
    absl::StatusOr<MotionClip> clip =
        RetargetText(DazBvh({DazFrame(skeleton, c.source, c.channel, 90)}), body);
    ASSERT_TRUE(clip.ok()) << clip.status();
    const int target = SmplIndex(c.target);
    for (int j = 0; j < kSmplNumJoints; ++j) {
      const Eigen::Vector3f r = JointRotation(*clip, 0, j);
      if (j == target) {
        EXPECT_NEAR(r.norm(), M_PI / 2, 1e-5) << c.source;
        EXPECT_NEAR(r.normalized().dot(axis), 1.0, 1e-5) << c.source;
      } else {
        EXPECT_LT(r.norm(), 1e-5) << c.source << " moved " << SmplJointNames()[j];
      }
    }
  }
}

TEST(BvhRetarget, UpAxisConventionIsApplied) {
  // The same skeleton declared Z-up: a rotation about the source's Z is then a turn about
  // the target's Y.
  const BvhMotion skeleton = DazSkeleton();
  absl::StatusOr<BvhMotion> bvh =
      ParseBvh(DazBvh({DazFrame(skeleton, "abdomen", BvhChannel::kZrotation, 90)}), "zup.bvh");
  ASSERT_TRUE(bvh.ok());
  absl::StatusOr<JointMapping> mapping = ParseJointMapping(
      R"({"source_up": "+z", "source_forward": "-y",
          "joints": {"pelvis": "hip", "spine1": "abdomen", "left_ankle": "lFoot"}})",
      "zup.json");
  ASSERT_TRUE(mapping.ok()) << mapping.status();
  RetargetOptions options;
  options.fps = 0;
  options.ground = false;
  // Read as Z-up, this Y-up skeleton lies on its back: its hip height along the target's
  // up axis is zero, so the scale must be given and the root path not fitted to the body.
  options.scale_root_to_body = false;
  absl::StatusOr<MotionClip> clip = RetargetBvh(*bvh, TinySmplBody(), *mapping, options);
  EXPECT_THAT(clip.status().message(), HasSubstr("hip height"));
  options.metres_per_unit = 0.01;
  clip = RetargetBvh(*bvh, TinySmplBody(), *mapping, options);
  ASSERT_TRUE(clip.ok()) << clip.status();
  const Eigen::Vector3f r = JointRotation(*clip, 0, SmplIndex("spine1"));
  EXPECT_NEAR(r.norm(), M_PI / 2, 1e-5);
  EXPECT_NEAR(std::abs(r.normalized().y()), 1.0, 1e-5);
}

TEST(BvhRetarget, RootPathIsScaledByHipHeightsAndGrounded) {
  const BvhMotion skeleton = DazSkeleton();
  std::vector<std::string> frames;
  for (int f = 0; f < 5; ++f) frames.push_back(ZeroFrame(skeleton, /*x=*/20.0 * f));
  absl::StatusOr<BvhMotion> bvh = ParseBvh(DazBvh(frames), "walk.bvh");
  ASSERT_TRUE(bvh.ok());
  absl::StatusOr<JointMapping> mapping = ReadJointMapping(MappingPath("cmu_daz_to_smpl.json"));
  ASSERT_TRUE(mapping.ok()) << mapping.status();
  const BodyModel body = TinySmplBody();
  RetargetOptions options;
  options.fps = 0;
  RetargetReport report;
  absl::StatusOr<MotionClip> clip = RetargetBvh(*bvh, body, *mapping, options, &report);
  ASSERT_TRUE(clip.ok()) << clip.status();
  // Source: root to ankle 5 + 40 + 42 = 87 cm; target: 0.95 - 0.08 = 0.87 m.
  EXPECT_NEAR(report.source_hip_height, 87.0, 1e-9);
  EXPECT_NEAR(report.target_hip_height, 0.87, 1e-6);
  EXPECT_NEAR(report.root_scale, 0.01, 1e-8);
  for (int f = 1; f < 5; ++f) {
    EXPECT_NEAR(clip->root_translation(f, 0) - clip->root_translation(f - 1, 0), 0.2, 1e-5);
  }
  // The lowest vertex (a toe at 0.02 m in the template) now touches y = 0.
  absl::StatusOr<BodyModelTensors> tensors = BodyModelTensors::Create(body, torch::kCPU);
  ASSERT_TRUE(tensors.ok());
  absl::StatusOr<std::vector<float>> lowest = LowestVertexPerFrame(*tensors, *clip);
  ASSERT_TRUE(lowest.ok()) << lowest.status();
  for (float y : *lowest) EXPECT_NEAR(y, 0.0f, 1e-5);
}

TEST(BvhRetarget, ResamplesAndDropsTheFirstFrame) {
  const BvhMotion skeleton = DazSkeleton();
  std::vector<std::string> frames;
  for (int f = 0; f < 21; ++f) frames.push_back(ZeroFrame(skeleton));  // 20 fps, 1 s
  absl::StatusOr<BvhMotion> bvh = ParseBvh(DazBvh(frames), "clip.bvh");
  ASSERT_TRUE(bvh.ok());
  absl::StatusOr<JointMapping> mapping = ReadJointMapping(MappingPath("cmu_daz_to_smpl.json"));
  ASSERT_TRUE(mapping.ok());
  RetargetOptions options;
  options.fps = 10;
  options.drop_first_frame = true;
  absl::StatusOr<MotionClip> clip = RetargetBvh(*bvh, TinySmplBody(), *mapping, options);
  ASSERT_TRUE(clip.ok()) << clip.status();
  EXPECT_DOUBLE_EQ(clip->fps, 10.0);
  EXPECT_NEAR(clip->num_frames(), 10, 1);
}

// A standing clip on the tiny body (T-pose, toes 0.02 m above the root's y) at 20 fps
// whose root height is `root_y(t)`, t in seconds.
MotionClip StandingClip(int frames, const std::function<double(double)>& root_y) {
  MotionClip clip;
  clip.fps = 20;
  clip.joint_rotations = RowMatrixXf::Zero(frames, 3 * kSmplNumJoints);
  clip.root_translation = RowMatrixXf::Zero(frames, 3);
  for (int f = 0; f < frames; ++f) clip.root_translation(f, 1) = root_y(f / clip.fps);
  return clip;
}

TEST(ClipGrounding, PlantedFeetAreGroundedInEveryFrame) {
  // A slow 3 cm bob (0.19 m/s at most) while standing: the feet are planted, so each
  // frame's lowest vertex is put on y = 0, not only the lowest frames.
  MotionClip clip = StandingClip(40, [](double t) { return 0.1 + 0.03 * std::sin(2 * M_PI * t); });
  absl::StatusOr<BodyModelTensors> tensors = BodyModelTensors::Create(TinySmplBody(), torch::kCPU);
  ASSERT_TRUE(tensors.ok());
  absl::StatusOr<ContactGroundingReport> report =
      GroundClipAtContacts(*tensors, ContactGroundingOptions{}, &clip);
  ASSERT_TRUE(report.ok()) << report.status();
  EXPECT_EQ(report->contact_frames, 40);
  absl::StatusOr<std::vector<float>> lowest = LowestVertexPerFrame(*tensors, clip);
  ASSERT_TRUE(lowest.ok());
  // Within the smoothing's few mm (ContactGroundingOptions::smoothing_seconds).
  for (float y : *lowest) EXPECT_NEAR(y, 0.0f, 0.01f);
}

TEST(ClipGrounding, JumpsStayInTheAirAndNothingSinks) {
  // Standing 1 s, a 0.5 s jump 0.3 m high (parabola, up to 2.4 m/s), standing 1 s; the
  // landing is 2 cm lower than the take-off (retargeting error).
  auto root_y = [](double t) {
    if (t < 1.0) return 0.0;
    if (t < 1.5) return 0.3 * (1 - std::pow((t - 1.25) / 0.25, 2)) - 0.04 * (t - 1.0);
    return -0.02;
  };
  MotionClip clip = StandingClip(50, root_y);
  absl::StatusOr<BodyModelTensors> tensors = BodyModelTensors::Create(TinySmplBody(), torch::kCPU);
  ASSERT_TRUE(tensors.ok());
  absl::StatusOr<ContactGroundingReport> report =
      GroundClipAtContacts(*tensors, ContactGroundingOptions{}, &clip);
  ASSERT_TRUE(report.ok()) << report.status();
  EXPECT_LT(report->contact_frames, 50);
  absl::StatusOr<std::vector<float>> lowest = LowestVertexPerFrame(*tensors, clip);
  ASSERT_TRUE(lowest.ok());
  for (int f = 0; f < 50; ++f) {
    EXPECT_GE((*lowest)[f], -1e-5f) << f;
    if (f < 20 || f >= 31) {
      EXPECT_NEAR((*lowest)[f], 0.0f, 0.01f) << f;
    }
  }
  EXPECT_GT((*lowest)[25], 0.25f);  // the top of the jump
  EXPECT_LT(report->max_step, 0.01f);  // the 2 cm are spread over the flight, no pop
}

TEST(JointMapping, UnknownJointNamesAreClearErrors) {
  const BvhMotion skeleton = DazSkeleton();
  const BodyModel body = TinySmplBody();
  absl::StatusOr<JointMapping> bad_target =
      ParseJointMapping(R"({"name": "m", "joints": {"pelvis": "hip", "tail": "abdomen"}})", "m.json");
  ASSERT_TRUE(bad_target.ok());
  absl::Status s = ResolveJointMapping(*bad_target, skeleton, body).status();
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(s.message(), HasSubstr("target joint 'tail'"));
  EXPECT_THAT(s.message(), HasSubstr("tiny-smpl"));

  absl::StatusOr<JointMapping> bad_source = ParseJointMapping(
      R"({"name": "m", "joints": {"pelvis": "hip", "left_hip": ["LeftUpLeg", "lThai"]}})", "m.json");
  ASSERT_TRUE(bad_source.ok());
  s = ResolveJointMapping(*bad_source, skeleton, body).status();
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(s.message(), HasSubstr("[LeftUpLeg, lThai]"));
  EXPECT_THAT(s.message(), HasSubstr("'left_hip'"));
  EXPECT_THAT(s.message(), HasSubstr("lThigh"));  // lists what the BVH has

  absl::StatusOr<JointMapping> no_root =
      ParseJointMapping(R"({"joints": {"spine1": "abdomen"}})", "m.json");
  ASSERT_TRUE(no_root.ok());
  EXPECT_THAT(ResolveJointMapping(*no_root, skeleton, body).status().message(),
              HasSubstr("root joint 'pelvis' is unmapped"));
}

TEST(JointMapping, MalformedFilesAreRejected) {
  EXPECT_THAT(ParseJointMapping("{", "a.json").status().message(), HasSubstr("a.json"));
  EXPECT_THAT(ParseJointMapping(R"({"joints": {}})", "a.json").status().message(),
              HasSubstr("\"joints\""));
  EXPECT_THAT(ParseJointMapping(R"({"joints": {"pelvis": 3}})", "a.json").status().message(),
              HasSubstr("joints.pelvis"));
  EXPECT_THAT(ParseJointMapping(R"({"source_up": "up", "joints": {"pelvis": "hip"}})", "a.json")
                  .status()
                  .message(),
              HasSubstr("source_up"));
  EXPECT_THAT(ParseJointMapping(R"({"source_up": "+y", "source_forward": "-y",
                                    "joints": {"pelvis": "hip"}})",
                                "a.json")
                  .status()
                  .message(),
              HasSubstr("perpendicular"));
  EXPECT_THAT(ParseJointMapping(R"({"rest_alignment": "yes", "joints": {"pelvis": "hip"}})",
                                "a.json")
                  .status()
                  .message(),
              HasSubstr("rest_alignment"));
  EXPECT_EQ(ReadJointMapping("/nonexistent/m.json").status().code(), absl::StatusCode::kNotFound);
}

TEST(JointMapping, ShippedMappingsParse) {
  for (const char* name : {"cmu_daz_to_smpl.json", "cmu_asf_to_smpl.json",
                           "cmu_mb_to_smpl.json", "cmu_daz_to_makehuman_cmu_mb.json",
                           "cmu_asf_to_makehuman_cmu_mb.json", "cmu_mb_to_makehuman_cmu_mb.json"}) {
    absl::StatusOr<JointMapping> m = ReadJointMapping(MappingPath(name));
    EXPECT_TRUE(m.ok()) << m.status();
  }
}

TEST(MotionDescriptions, ParsesTsvAndLabelsActions) {
  absl::StatusOr<std::map<std::string, std::string>> d = ParseDescriptionsTsv(
      "clip\tdescription\n02_01\twalk\r\n\n02_03\trun/jog\n", "d.tsv");
  ASSERT_TRUE(d.ok()) << d.status();
  EXPECT_EQ(d->size(), 2u);
  EXPECT_EQ(d->at("02_03"), "run/jog");
  EXPECT_THAT(ParseDescriptionsTsv("02_01 walk\n", "d.tsv").status().message(),
              HasSubstr("d.tsv:1:"));
  EXPECT_THAT(ParseDescriptionsTsv("a\twalk\na\trun\n", "d.tsv").status().message(),
              HasSubstr("d.tsv:2: clip 'a' is listed twice"));
  EXPECT_EQ(ActionLabelFromDescription("walk"), "walk");
  EXPECT_EQ(ActionLabelFromDescription("slow walk"), "walk");
  EXPECT_EQ(ActionLabelFromDescription("walk/stride"), "walk");
  EXPECT_EQ(ActionLabelFromDescription("run/jog"), "run");
  EXPECT_EQ(ActionLabelFromDescription("jump, balance"), "jump");
  EXPECT_EQ(ActionLabelFromDescription("forward jump"), "jump");
  EXPECT_EQ(ActionLabelFromDescription("Jumping Jacks"), "jumping_jacks");
  EXPECT_EQ(ActionLabelFromDescription("salsa dance"), "other");
}

// ---- Every CMU clip onto the real bodies ----

struct ClipCheck {
  float height = 0;         // median over frames: top of the head to the lowest vertex, m
  float lowest_p10 = 0;     // 10th percentile of the per-frame lowest vertex, m
  float lowest_median = 0;  // median of the per-frame lowest vertex, m
  float lowest_min = 0;     // lowest vertex over the whole clip, m
  bool finite = true;
};

// Poses the clip on `tensors` in batches; the head's vertices are those weighted most to
// `head_joint`.
ClipCheck CheckClip(const BodyModelTensors& tensors, const MotionClip& clip,
                    const std::vector<int64_t>& head_vertices) {
  torch::NoGradGuard no_grad;
  ClipCheck check;
  check.finite = clip.joint_rotations.allFinite() && clip.root_translation.allFinite();
  std::vector<float> heights, lowest;
  const torch::Tensor head_index = torch::tensor(head_vertices, torch::kLong);
  for (int start = 0; start < clip.num_frames(); start += 64) {
    const int count = std::min(64, clip.num_frames() - start);
    torch::Tensor pose = torch::from_blob(const_cast<float*>(clip.joint_rotations.row(start).data()),
                                          {count, clip.num_joints(), 3}, torch::kFloat);
    torch::Tensor trans = torch::from_blob(const_cast<float*>(clip.root_translation.row(start).data()),
                                           {count, 3}, torch::kFloat);
    absl::StatusOr<BodyForwardOutput> out = tensors.Forward({}, pose, trans);
    EXPECT_TRUE(out.ok()) << out.status();
    if (!out.ok()) return check;
    torch::Tensor y = out->vertices.select(2, 1);
    check.finite = check.finite && torch::isfinite(out->vertices).all().item<bool>();
    torch::Tensor low = std::get<0>(y.min(1)).contiguous();
    torch::Tensor top = std::get<0>(y.index_select(1, head_index).max(1)).contiguous();
    for (int i = 0; i < count; ++i) {
      lowest.push_back(low[i].item<float>());
      heights.push_back(top[i].item<float>() - low[i].item<float>());
    }
  }
  check.height = Percentile(heights, 0.5);
  check.lowest_p10 = Percentile(lowest, 0.1);
  check.lowest_median = Percentile(lowest, 0.5);
  check.lowest_min = *std::min_element(lowest.begin(), lowest.end());
  return check;
}

std::vector<int64_t> HeadVertices(const BodyModel& body, const std::string& head) {
  int head_joint = -1;
  for (int j = 0; j < body.num_joints(); ++j) {
    if (body.joint_names[j] == head) head_joint = j;
  }
  std::vector<int64_t> vertices;
  for (int v = 0; v < body.num_vertices(); ++v) {
    Eigen::Index best;
    body.weights.row(v).maxCoeff(&best);
    if (best == head_joint) vertices.push_back(v);
  }
  return vertices;
}

// The ground-correction step bound (below): between two 20 fps frames the root's ground
// correction changes by less than kGroundStepBound + kStepPerRootTravel times the
// source root's own vertical travel in those frames (on the target's scale).
//
// Why it scales with that travel: the correction is what puts the retargeted feet on the
// ground, i.e. it follows the target's foot error, the difference between the source's
// legs and the target's legs posed with the same rotations. That error depends on how
// bent the legs are. While the performer stands, walks or runs the legs' geometry changes
// slowly at the root's height and the correction steps by at most 1.4 cm; when the
// performer drops into a deep squat or climbs down to the ground the hip travels tens of
// cm in a frame pair, the knees and hips fold at the same rate, and the foot error (and
// with it the correction) changes by a part of that travel: with a foot planted, the
// leg folds by no more than the hip travels, so the correction's extra step is held to
// that travel (k = 1). The travel is the largest within the grounding's smoothing window
// (CheckGroundSteps), since the correction is smoothed over it. Measured per frame pair
// alone: indian_07 (a deep squat) steps by 3.4 cm where its root drops 2.4 cm on the
// procedural body (k needed 0.71), by 2.7 cm where it drops 0.6 cm on the MakeHuman body
// (1.23: the fold of the frames beside it); bvh-mb/01_12 (lowering to the ground) 2.5 cm,
// bvh-mb/03_03 (uneven terrain) 2.2 cm; the other clips at most 2.05 cm. A
// correction that jumps while the source's root holds still (a pop, the 3-22 cm of a
// root-only lift) still fails.
constexpr double kGroundStepBound = 0.02;   // metres
constexpr double kStepPerRootTravel = 1.0;  // metres of correction per metre of root travel

struct GroundStepCheck {
  double max_step = 0;          // largest |correction(f) - correction(f - 1)|, m
  double travel_at_max = 0;     // the source root's |dy| in that frame pair, m
  double max_excess = 0;        // largest step - kStepPerRootTravel * travel, m
  int excess_frame = 0;         // its frame f
  double step_at_excess = 0, travel_at_excess = 0;
  double k_needed = 0;          // smallest k that keeps every step below 2 cm + k * travel
};

// `ungrounded` is the retarget with RetargetOptions::ground = false (the source root's
// height on the target's scale), `grounded` the same with grounding: same frames.
// `window`: the grounding smooths the correction over ContactGroundingOptions::
// smoothing_seconds, so a step at frame f carries the leg fold of the frame pairs within
// that many frames of it; the travel is the largest per-pair travel among them.
GroundStepCheck CheckGroundSteps(const MotionClip& ungrounded, const MotionClip& grounded,
                                 int window) {
  GroundStepCheck check;
  const int n = grounded.num_frames();
  auto pair_travel = [&](int g) {
    return static_cast<double>(
        std::abs(ungrounded.root_translation(g, 1) - ungrounded.root_translation(g - 1, 1)));
  };
  for (int f = 1; f < n; ++f) {
    const double raw0 = ungrounded.root_translation(f - 1, 1), raw1 = ungrounded.root_translation(f, 1);
    const double step = std::abs((raw1 - grounded.root_translation(f, 1)) -
                                 (raw0 - grounded.root_translation(f - 1, 1)));
    double travel = 0;
    for (int g = std::max(1, f - window); g <= std::min(n - 1, f + window); ++g) {
      travel = std::max(travel, pair_travel(g));
    }
    if (step > check.max_step) {
      check.max_step = step;
      check.travel_at_max = travel;
    }
    const double excess = step - kStepPerRootTravel * travel;
    if (f == 1 || excess > check.max_excess) {
      check.max_excess = excess;
      check.excess_frame = f;
      check.step_at_excess = step;
      check.travel_at_excess = travel;
    }
    if (step > kGroundStepBound) {
      check.k_needed = std::max(check.k_needed, (step - kGroundStepBound) / std::max(1e-9, travel));
    }
  }
  return check;
}

// The CMU mappings onto one target, in the order ChooseJointMapping tries them: the
// Daz-style bvh/ clips, the ASF-style one (16_01) and the MotionBuilder-style bvh-mb/.
struct CmuMappingFiles {
  std::string daz, asf, mb;
};

void ImportAllCmuClips(const BodyModel& body, const CmuMappingFiles& files,
                       const std::string& head_joint) {
  std::vector<JointMapping> mappings;
  for (const std::string& name : {files.daz, files.asf, files.mb}) {
    absl::StatusOr<JointMapping> m = ReadJointMapping(MappingPath(name));
    ASSERT_TRUE(m.ok()) << m.status();
    mappings.push_back(*m);
  }
  absl::StatusOr<std::vector<testing::CmuClip>> clips =
      testing::ListCmuClips(testing::SharedDataDirectory());
  ASSERT_TRUE(clips.ok()) << clips.status();
  ASSERT_GE(clips->size(), 153u);
  absl::StatusOr<BodyModelTensors> tensors = BodyModelTensors::Create(body, torch::kCPU);
  ASSERT_TRUE(tensors.ok()) << tensors.status();
  const std::vector<int64_t> head = HeadVertices(body, head_joint);
  ASSERT_FALSE(head.empty());

  const auto start = std::chrono::steady_clock::now();
  int frames = 0;
  std::map<std::string, int> clips_per_mapping;
  float min_height = 1e9, max_height = 0, worst_ground = 0;
  for (const testing::CmuClip& c : *clips) {
    const std::string& path = c.path;
    const std::string& stem = c.stem;
    absl::StatusOr<BvhMotion> bvh = ReadBvh(path);
    ASSERT_TRUE(bvh.ok()) << bvh.status();
    absl::StatusOr<const JointMapping*> mapping = ChooseJointMapping(mappings, *bvh, body);
    ASSERT_TRUE(mapping.ok()) << path << ": " << mapping.status();
    ++clips_per_mapping[(*mapping)->name];
    RetargetOptions options;
    options.fps = 20;
    // The conversions prepend a T-pose frame, except 16_01's (measured in the clip).
    options.drop_first_frame = testing::FirstFrameIsAddedRestPose(*bvh);
    options.body_tensors = &*tensors;
    RetargetReport report;
    absl::StatusOr<MotionClip> clip = RetargetBvh(*bvh, body, **mapping, options, &report);
    ASSERT_TRUE(clip.ok()) << path << ": " << clip.status();
    // The same retarget without grounding: its root height is the source's own root
    // height on the target's scale, so the difference is the ground correction per frame.
    RetargetOptions ungrounded_options = options;
    ungrounded_options.ground = false;
    absl::StatusOr<MotionClip> ungrounded = RetargetBvh(*bvh, body, **mapping, ungrounded_options);
    ASSERT_TRUE(ungrounded.ok()) << path << ": " << ungrounded.status();
    ASSERT_EQ(ungrounded->num_frames(), clip->num_frames()) << path;
    const GroundStepCheck steps = CheckGroundSteps(
        *ungrounded, *clip,
        /*window=*/static_cast<int>(std::ceil(options.contact.smoothing_seconds * clip->fps - 1e-9)));
    EXPECT_NEAR(steps.max_step, report.max_ground_step, 1e-4) << path;
    ASSERT_TRUE(ValidateMotionClip(*clip, body.num_joints()).ok()) << path;
    frames += clip->num_frames();
    const ClipCheck check = CheckClip(*tensors, *clip, head);
    std::printf("[%s] %s/%s height %.3f m, lowest vertex: median %+.4f p10 %+.4f min %+.4f m;"
                " %d/%d contact frames, max ground step %.4f m (source root travel %.4f m there);"
                " largest step - k*travel %.4f m (frame %d: step %.4f, travel %.4f);"
                " k needed for 2 cm %.3f\n",
                body.id.c_str(), c.folder.c_str(), stem.c_str(), check.height,
                check.lowest_median, check.lowest_p10, check.lowest_min, report.contact_frames,
                clip->num_frames(), report.max_ground_step, steps.travel_at_max, steps.max_excess,
                steps.excess_frame, steps.step_at_excess, steps.travel_at_excess, steps.k_needed);
    EXPECT_TRUE(check.finite) << path;
    // 09_10 ("run") is a damaged capture, not a retarget error: in the BVH itself (forward
    // kinematics of the source skeleton) the head is 0.86 m above the lowest foot at the
    // median frame against 1.35-1.40 m in every other clip, the swing foot rises above the
    // hip, the hip's forward speed jumps between 4 and 8 m/s and the T-pose frame sits 1 m
    // below the motion. Its retarget faithfully measures 1.10 m (procedural) / 1.16 m
    // (MakeHuman), so only its height bound is relaxed.
    const bool damaged = c.folder == "bvh" && stem == "09_10";
    // A clip spent in a deep stance is shorter by how far its hip drops, measured in the
    // BVH itself (testing::MedianStance): the bound is on the height with that drop, at
    // the target's hip height, added back. martial_10 (karate stances) keeps its hip at
    // 0.67 of its rest height at the median frame and measures 1.37 m; walks and dances
    // stand at 0.84-1.0.
    const double stance = testing::MedianStance(*bvh);
    const float crouch = static_cast<float>(report.target_hip_height * std::max(0.0, 1.0 - stance));
    EXPECT_GE(check.height + crouch, damaged ? 1.0f : 1.4f) << path << ": stance " << stance;
    EXPECT_LE(check.height, 2.1f) << path;
    // Contact grounding lifts any frame that would sink: no frame penetrates the ground
    // (beyond float rounding).
    EXPECT_GE(check.lowest_min, -1e-4f) << path;
    // 09_10's damaged capture has no foot plant to ground on (no contact frame: its
    // "stance" foot slides and its swing foot rises above the hip), so the ground checks
    // below do not apply to it.
    if (!damaged) {
      // The feet touch the ground in most frames (issue 4: within 2 cm), unless the
      // performer spends most of the clip above the floor (testing::MedianHeightAboveFloor,
      // from the BVH): on raised blocks ("walk on uneven terrain", 03_01-03_04) or on the
      // playground's bars (subject 01: climb, hang, sit). There the ground is not the
      // plane y = 0 and the median frame says nothing about it.
      const double above_floor = testing::MedianHeightAboveFloor(*bvh);
      // The runs 09_01-09_09 spend about half their frames in flight; they reach
      // 0.4-1.6 cm (1.3-2.4 cm before contacts were found by horizontal speed).
      if (above_floor < testing::kOffTheFloor) {
        EXPECT_NEAR(check.lowest_median, 0.0f, 0.02f) << path << ": " << above_floor
                                                      << " hip heights above the floor";
      }
      // The root's correction is smooth: landing feet are raised by leg IK, not by
      // lifting the body, and it changes by at most 1.4 cm between 20 fps frames on
      // both bodies (3-22 cm when the root alone was lifted), plus kStepPerRootTravel of
      // the source root's own vertical travel in that frame pair (see CheckGroundSteps).
      // A performer who spends part of the clip in a deep squat (testing::DeepSquatFraction
      // from the BVH; indian_07) folds the legs so far that the retargeted foot's error,
      // which the correction follows, changes with the knee and ankle angles of two
      // differently proportioned legs more than with the root: for such a clip the step
      // may be twice the bound (indian_07 on the MakeHuman body: 2.1 cm over its root's
      // travel at frame 71).
      const double squat = testing::DeepSquatFraction(*bvh);
      const double bound = squat >= 0.05 ? 2 * kGroundStepBound : kGroundStepBound;
      EXPECT_LT(steps.max_excess, bound)
          << path << " (" << squat << " of its frames in a deep squat)"
          << ": ground step " << steps.step_at_excess << " m where the source root moved "
          << steps.travel_at_excess << " m (target scale), frame " << steps.excess_frame;
    }
    min_height = std::min(min_height, check.height);
    max_height = std::max(max_height, check.height);
    worst_ground = std::max(worst_ground, std::abs(check.lowest_median));
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("[%s] %zu clips, %d frames at 20 fps in %.2f s (incl. checks); height %.3f..%.3f m;"
              " worst |median lowest vertex| %.4f m\n",
              body.id.c_str(), clips->size(), frames, seconds, min_height, max_height, worst_ground);
  // Every folder has its mapping: 89 Daz-style and 1 ASF-style clip in bvh/, 63
  // MotionBuilder-style in bvh-mb/.
  EXPECT_EQ(clips_per_mapping[mappings[0].name], 89);
  EXPECT_EQ(clips_per_mapping[mappings[1].name], 1);
  EXPECT_EQ(clips_per_mapping[mappings[2].name], 63);
  // Captions: ImportBvhFile attaches the TSV's description and action.
  const std::map<std::string, std::string> descriptions = {{clips->front().stem,
                                                            clips->front().description}};
  absl::StatusOr<MotionClip> one =
      ImportBvhFile(clips->front().path, body, mappings[0], RetargetOptions{}, &descriptions);
  ASSERT_TRUE(one.ok()) << one.status();
  EXPECT_EQ(one->captions.size(), 1u);
  EXPECT_NE(one->action, "");
}

TEST(BvhRetargetCmu, EveryClipImportsOntoTheProceduralBody) {
  SMD_SHARED_FILE_OR_SKIP(tsv, "cmu-mocap/descriptions.tsv");
  SMD_SHARED_FILE_OR_SKIP(tsv_mb, "cmu-mocap/bvh-mb/descriptions.tsv");
  absl::StatusOr<BodyModel> body = BuildProceduralBody();
  ASSERT_TRUE(body.ok()) << body.status();
  ImportAllCmuClips(*body, {"cmu_daz_to_smpl.json", "cmu_asf_to_smpl.json", "cmu_mb_to_smpl.json"},
                    "head");
}

TEST(BvhRetargetCmu, EveryClipImportsOntoTheMakeHumanBody) {
  SMD_SHARED_FILE_OR_SKIP(tsv, "cmu-mocap/descriptions.tsv");
  SMD_SHARED_FILE_OR_SKIP(tsv_mb, "cmu-mocap/bvh-mb/descriptions.tsv");
  SMD_SHARED_FILE_OR_SKIP(rig, "makehuman/rigs/standard/rig.cmu_mb.json");
  MakeHumanImportOptions options;
  options.asset_dir = testing::SharedDataDirectory() + "/makehuman";
  options.num_samples = 40;  // the mean body is what is tested; fewer samples import faster
  options.num_components = 4;
  absl::StatusOr<BodyModel> body = ImportMakeHuman(options);
  ASSERT_TRUE(body.ok()) << body.status();
  ImportAllCmuClips(*body,
                    {"cmu_daz_to_makehuman_cmu_mb.json", "cmu_asf_to_makehuman_cmu_mb.json",
                     "cmu_mb_to_makehuman_cmu_mb.json"},
                    "Head");
}

TEST(BvhRetargetCmu, FirstFrameOfACmuClipIsNearlyZero) {
  SMD_SHARED_FILE_OR_SKIP(path, "cmu-mocap/bvh/02_01.bvh");
  absl::StatusOr<BvhMotion> bvh = ReadBvh(path);
  ASSERT_TRUE(bvh.ok());
  absl::StatusOr<JointMapping> mapping = ReadJointMapping(MappingPath("cmu_daz_to_smpl.json"));
  ASSERT_TRUE(mapping.ok());
  RetargetOptions options;
  options.fps = 0;
  options.ground = false;
  absl::StatusOr<MotionClip> clip = RetargetBvh(*bvh, TinySmplBody(), *mapping, options);
  ASSERT_TRUE(clip.ok()) << clip.status();
  // The conversion's T-pose frame is within a few degrees of all-zero rotations (measured
  // 0.074 rad at most on 02_01).
  EXPECT_LT(clip->joint_rotations.row(0).cwiseAbs().maxCoeff(), 0.1f);
}

}  // namespace
}  // namespace smd
