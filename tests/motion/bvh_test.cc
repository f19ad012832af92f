#include "core/motion/bvh.h"

#include <algorithm>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/motion/cmu_clips.h"
#include "tests/testing/shared_data.h"

namespace smd {
namespace {

using ::testing::HasSubstr;

// A two-bone chain: root with 6 channels, an elbow rotating about X then Y then Z order
// "Xrotation Zrotation Yrotation", an End Site.
constexpr char kChain[] =
    "HIERARCHY\n"
    "ROOT Hips\n"
    "{\n"
    "  OFFSET 0 0 0\n"
    "  CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n"
    "  JOINT Upper Arm\n"  // names may contain spaces
    "  {\n"
    "    OFFSET 0 10 0\n"
    "    CHANNELS 3 Xrotation Zrotation Yrotation\n"
    "    End Site\n"
    "    {\n"
    "      OFFSET 0 5 0\n"
    "    }\n"
    "  }\n"
    "}\n"
    "MOTION\n"
    "Frames: 3\n"
    "Frame Time: 0.5\n"
    "1 2 3 0 0 0 0 0 0\n"
    "1 2 3 0 0 0 90 0 0\n"
    "\n"
    "1 2 3 90 0 0 0 0 0\n";

TEST(Bvh, ParsesHierarchyChannelsAndFrames) {
  absl::StatusOr<BvhMotion> m = ParseBvh(kChain, "chain.bvh");
  ASSERT_TRUE(m.ok()) << m.status();
  ASSERT_EQ(m->joints.size(), 3u);
  EXPECT_EQ(m->joints[1].name, "Upper Arm");
  EXPECT_EQ(m->joints[2].name, "Upper Arm_end");
  EXPECT_TRUE(m->joints[2].end_site);
  EXPECT_EQ(m->joints[1].parent, 0);
  EXPECT_EQ(m->joints[1].first_channel, 6);
  EXPECT_EQ(m->num_frames(), 3);
  EXPECT_DOUBLE_EQ(m->fps(), 2.0);
  EXPECT_EQ(m->FindJoint("Hips"), 0);
  EXPECT_EQ(m->FindJoint("nope"), -1);
}

// The value columns follow the joints in file order, so a joint has one CHANNELS line and
// it comes before its children.
TEST(Bvh, RejectsChannelsThatBreakJointOrder) {
  const std::string second =
      "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 1 Xposition\n"
      " CHANNELS 1 Yposition\n}\nMOTION\nFrames: 1\nFrame Time: 0.1\n0 0\n";
  absl::Status twice = ParseBvh(second, "twice.bvh").status();
  EXPECT_THAT(twice.message(), HasSubstr("twice.bvh"));
  EXPECT_THAT(twice.message(), HasSubstr("second CHANNELS"));
  const std::string late =
      "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n JOINT Leg\n {\n  OFFSET 0 -1 0\n"
      "  CHANNELS 1 Xrotation\n }\n CHANNELS 1 Xposition\n}\nMOTION\nFrames: 1\n"
      "Frame Time: 0.1\n0 0\n";
  absl::Status after = ParseBvh(late, "late.bvh").status();
  EXPECT_THAT(after.message(), HasSubstr("late.bvh"));
  EXPECT_THAT(after.message(), HasSubstr("after its child joints"));
}

TEST(Bvh, ForwardKinematicsFollowsChannelOrder) {
  absl::StatusOr<BvhMotion> m = ParseBvh(kChain, "chain.bvh");
  ASSERT_TRUE(m.ok());
  // Frame 0: rest. Root at (1,2,3), elbow 10 up, tip 15 up.
  std::vector<Eigen::Vector3d> p = BvhGlobalPositions(*m, 0);
  EXPECT_LT((p[2] - Eigen::Vector3d(1, 17, 3)).norm(), 1e-9);
  // Frame 1: elbow rotates +90 degrees about X: the tip (0,5,0) goes to (0,0,5).
  p = BvhGlobalPositions(*m, 1);
  EXPECT_LT((p[1] - Eigen::Vector3d(1, 12, 3)).norm(), 1e-9);
  EXPECT_LT((p[2] - Eigen::Vector3d(1, 12, 8)).norm(), 1e-9);
  // Frame 2: root rotates +90 about Z: up (0,1,0) becomes (-1,0,0).
  p = BvhGlobalPositions(*m, 2);
  EXPECT_LT((p[2] - Eigen::Vector3d(1 - 15, 2, 3)).norm(), 1e-9);
}

TEST(Bvh, ResamplingKeepsDurationAndInterpolatesRotations) {
  absl::StatusOr<BvhMotion> m = ParseBvh(kChain, "chain.bvh");
  ASSERT_TRUE(m.ok());
  const BvhMotion fine = ResampleBvh(*m, /*fps=*/4.0);
  EXPECT_EQ(fine.num_frames(), 5);  // 1 s at 4 fps, both ends included
  // Original frames are reproduced exactly at their own times.
  for (int f : {0, 2, 4}) {
    const auto a = BvhGlobalPositions(fine, f);
    const auto b = BvhGlobalPositions(*m, f / 2);
    for (size_t j = 0; j < a.size(); ++j) EXPECT_LT((a[j] - b[j]).norm(), 1e-9);
  }
  // Halfway through the elbow's 90-degree turn: 45 degrees.
  const auto half = BvhGlobalPositions(fine, 1);
  EXPECT_LT((half[2] - Eigen::Vector3d(1, 12 + 5 * M_SQRT1_2, 3 + 5 * M_SQRT1_2)).norm(), 1e-9);
  const BvhMotion dropped = DropFirstFrames(*m, 1);
  EXPECT_EQ(dropped.num_frames(), 2);
  EXPECT_EQ(dropped.values.row(0), m->values.row(1));
}

struct BadBvh {
  const char* name;
  std::string text;
  const char* message;
};

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  s.replace(s.find(from), from.size(), to);
  return s;
}

class BvhBadInput : public ::testing::TestWithParam<BadBvh> {};

TEST_P(BvhBadInput, FailsNamingFileLineAndProblem) {
  absl::StatusOr<BvhMotion> m = ParseBvh(GetParam().text, "bad.bvh");
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(m.status().message()), HasSubstr(GetParam().message));
}

INSTANTIATE_TEST_SUITE_P(
    Cases, BvhBadInput,
    ::testing::Values(
        BadBvh{"bad_channel", Replace(kChain, "Zrotation Yrotation\n    End", "Zrotation Wrotation\n    End"),
               "bad.bvh:9: unknown channel 'Wrotation'"},
        BadBvh{"bad_offset", Replace(kChain, "OFFSET 0 10 0", "OFFSET 0 ten 0"),
               "bad.bvh:8: malformed OFFSET value 'ten'"},
        BadBvh{"short_frame", Replace(kChain, "1 2 3 0 0 0 90 0 0", "1 2 3 0 0 0 90 0"),
               "bad.bvh:20: frame 1 has 8 values, the hierarchy has 9 channels"},
        BadBvh{"bad_value", Replace(kChain, "1 2 3 0 0 0 90 0 0", "1 2 3 0 0 0 9x 0 0"),
               "bad.bvh:20: malformed value '9x'"},
        BadBvh{"nan_value", Replace(kChain, "1 2 3 0 0 0 90 0 0", "1 2 3 0 0 0 nan 0 0"),
               "bad.bvh:20: value is not finite"},
        BadBvh{"frame_count", Replace(kChain, "Frames: 3", "Frames: 4"),
               "bad.bvh: 'Frames: 4' but the file has 3 frame lines"},
        BadBvh{"too_many_frames", Replace(kChain, "Frames: 3", "Frames: 2"),
               "bad.bvh:22: more frame lines than 'Frames: 2'"},
        BadBvh{"unknown_keyword", Replace(kChain, "    End Site\n", "    Bogus\n"),
               "bad.bvh:10: unexpected 'Bogus' in joint 'Upper Arm'"},
        BadBvh{"unbalanced", std::string(kChain).substr(0, 120), "unexpected end of file"},
        BadBvh{"frame_time", Replace(kChain, "Frame Time: 0.5", "Frame Time: 0"),
               "bad.bvh: frame time must be positive"},
        BadBvh{"not_bvh", "hello", "bad.bvh:1: expected 'HIERARCHY', found 'hello'"}),
    [](const ::testing::TestParamInfo<BadBvh>& info) { return std::string(info.param.name); });

// The 153 CMU clips of both folders (cmu-mocap/README): bvh/ in centimetres, 89 clips in
// the Daz/Poser skeleton (hip, abdomen, ...) and 16_01 in CMU's own ASF skeleton
// (lhipjoint, lfemur, ...); bvh-mb/ in the MotionBuilder-style skeleton (Hips, LeftUpLeg,
// ...) in CMU's ASF units (1/0.45 inch). 120 fps, except subjects 60 and 61 (60 fps, as
// CMU's index lists them) and 16_01 (30 fps).
TEST(Bvh, EveryCmuClipParsesWithAStandingHip) {
  SMD_SHARED_FILE_OR_SKIP(tsv, "cmu-mocap/descriptions.tsv");
  SMD_SHARED_FILE_OR_SKIP(tsv_mb, "cmu-mocap/bvh-mb/descriptions.tsv");
  absl::StatusOr<std::vector<testing::CmuClip>> clips = testing::ListCmuClips(testing::SharedDataDirectory());
  ASSERT_TRUE(clips.ok()) << clips.status();
  std::map<std::string, int> per_skeleton;
  int with_rest_frame = 0;
  for (const testing::CmuClip& clip : *clips) {
    SCOPED_TRACE(clip.path);
    absl::StatusOr<BvhMotion> m = ReadBvh(clip.path);
    ASSERT_TRUE(m.ok()) << m.status();
    EXPECT_GT(m->num_frames(), 10);
    EXPECT_FALSE(clip.description.empty()) << "not in its folder's descriptions.tsv";
    const std::string skeleton = m->FindJoint("abdomen") >= 0    ? "daz"
                                 : m->FindJoint("lfemur") >= 0   ? "asf"
                                 : m->FindJoint("LeftUpLeg") >= 0 ? "mb"
                                                                  : "unknown";
    ++per_skeleton[clip.folder + "/" + skeleton];
    ASSERT_GE(m->FindJoint(clip.folder == "bvh" ? "hip" : "Hips"), 0);
    const std::string subject = clip.stem.substr(0, clip.stem.find('_'));
    const double fps = skeleton == "asf" ? 30.0 : (subject == "60" || subject == "61") ? 60.0 : 120.0;
    EXPECT_NEAR(m->fps(), fps, 0.01);
    // Frame 0 is the rest pose the conversion adds (all but 16_01), with the hip about
    // 85-95 cm (bvh/) or 17-18 units of 5.64 cm (bvh-mb/) above the feet.
    if (testing::FirstFrameIsAddedRestPose(*m)) {
      ++with_rest_frame;
      const std::vector<Eigen::Vector3d> p = BvhGlobalPositions(*m, 0);
      double lowest = 1e9;
      for (const auto& q : p) lowest = std::min(lowest, q.y());
      const double hip = p[0].y() - lowest;
      if (clip.folder == "bvh") {
        EXPECT_NEAR(hip, 90.0, 10.0);
      } else {
        EXPECT_NEAR(hip, 17.5, 1.0);
      }
    } else {
      EXPECT_EQ(clip.stem, "16_01") << "frame 0 to 1 changes by " << testing::LargestPoseChange(*m, 0, 1)
                                    << " hip heights";
    }
  }
  EXPECT_EQ(clips->size(), 153u);
  EXPECT_EQ(per_skeleton["bvh/daz"], 89);
  EXPECT_EQ(per_skeleton["bvh/asf"], 1);
  EXPECT_EQ(per_skeleton["bvh-mb/mb"], 63);
  EXPECT_EQ(with_rest_frame, 152);
}

}  // namespace
}  // namespace smd
