#include "core/body/poses.h"

#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/util/file_util.h"

namespace smd {
namespace {

using ::testing::HasSubstr;

TEST(Poses, TPoseIsZero) {
  const BodyPose pose = TPose();
  EXPECT_EQ(pose.rotations.rows(), kSmplNumJoints);
  EXPECT_TRUE(pose.rotations.isZero(0.0f));
  EXPECT_TRUE(pose.translation.isZero(0.0f));
}

TEST(Poses, APoseLowersBothShouldersSymmetrically) {
  const BodyPose pose = APose();
  const float left = pose.rotations(16, 2), right = pose.rotations(17, 2);
  EXPECT_LT(left, 0.0f);  // the +X arm rotates towards -Y
  EXPECT_EQ(right, -left);
  EXPECT_GE(-left, 40.0f * 3.14159265f / 180.0f);
  EXPECT_LE(-left, 45.0f * 3.14159265f / 180.0f);
  BodyPose rest = pose;
  rest.rotations(16, 2) = rest.rotations(17, 2) = 0.0f;
  EXPECT_TRUE(rest.rotations.isZero(0.0f));
}

TEST(Poses, JointNamesAndMirrorAreConsistent) {
  const auto& names = SmplJointNames();
  const auto& mirror = SmplJointMirror();
  EXPECT_STREQ(names[0], "pelvis");
  EXPECT_STREQ(names[23], "right_hand");
  for (int j = 0; j < kSmplNumJoints; ++j) {
    EXPECT_EQ(mirror[mirror[j]], j);
    std::string name = names[j], mirrored = names[mirror[j]];
    if (name.rfind("left_", 0) == 0) {
      EXPECT_EQ(mirrored, "right_" + name.substr(5));
    } else if (name.rfind("right_", 0) == 0) {
      EXPECT_EQ(mirrored, "left_" + name.substr(6));
    } else {
      EXPECT_EQ(mirror[j], j) << name;
    }
  }
}

TEST(Poses, LimitsAreOrderedAndHingesBendOneWay) {
  const auto& limits = SmplJointLimits();
  for (int j = 0; j < kSmplNumJoints; ++j) {
    for (int c = 0; c < 3; ++c) EXPECT_LE(limits[j].min(c), limits[j].max(c)) << j << " " << c;
  }
  for (int knee : {4, 5}) {
    EXPECT_GE(limits[knee].min.x(), 0.0f);
    EXPECT_GT(limits[knee].max.x(), 1.0f);
  }
  EXPECT_LE(limits[18].max.y(), 0.0f);  // left elbow: -Y only
  EXPECT_GE(limits[19].min.y(), 0.0f);  // right elbow: +Y only
}

TEST(Poses, RandomPoseRespectsLimitsAndIsDeterministic) {
  const auto& limits = SmplJointLimits();
  for (uint32_t seed = 0; seed < 50; ++seed) {
    const BodyPose pose = RandomPose(seed);
    ASSERT_EQ(pose.rotations.rows(), kSmplNumJoints);
    for (int j = 0; j < kSmplNumJoints; ++j) {
      for (int c = 0; c < 3; ++c) {
        EXPECT_GE(pose.rotations(j, c), limits[j].min(c));
        EXPECT_LE(pose.rotations(j, c), limits[j].max(c));
      }
    }
    EXPECT_EQ(pose.rotations, RandomPose(seed).rotations);
  }
  EXPECT_NE(RandomPose(1).rotations, RandomPose(2).rotations);
  EXPECT_FALSE(RandomPose(1).rotations.isZero());
}

std::string PoseJson(int joints, const std::string& extra = "") {
  std::string json = "{\"pose\": [";
  for (int j = 0; j < joints; ++j) json += (j ? ", " : "") + std::string("[0.1, 0, -0.2]");
  return json + "]" + extra + "}";
}

TEST(Poses, ParsesPoseFiles) {
  const std::string path = ::testing::TempDir() + "/poses_test/pose.json";
  ASSERT_TRUE(WriteFileAtomically(path, PoseJson(24, ", \"translation\": [1, 2, 3.5]")).ok());
  absl::StatusOr<BodyPose> pose = ReadPoseFile(path, kSmplNumJoints);
  ASSERT_TRUE(pose.ok()) << pose.status();
  EXPECT_FLOAT_EQ(pose->rotations(23, 0), 0.1f);
  EXPECT_FLOAT_EQ(pose->rotations(5, 2), -0.2f);
  EXPECT_EQ(pose->translation, Eigen::Vector3f(1.0f, 2.0f, 3.5f));
  absl::StatusOr<BodyPose> no_translation = ParsePose(PoseJson(5), "mem", /*num_joints=*/5);
  ASSERT_TRUE(no_translation.ok()) << no_translation.status();
  EXPECT_TRUE(no_translation->translation.isZero(0.0f));
}

TEST(Poses, PoseFileErrorsNameTheFileAndField) {
  const auto expect_error = [](const std::string& json, const std::string& fragment) {
    const absl::StatusOr<BodyPose> pose = ParsePose(json, "bad_pose.json", kSmplNumJoints);
    ASSERT_FALSE(pose.ok());
    EXPECT_EQ(pose.status().code(), absl::StatusCode::kInvalidArgument);
    EXPECT_THAT(std::string(pose.status().message()), HasSubstr("bad_pose.json"));
    EXPECT_THAT(std::string(pose.status().message()), HasSubstr(fragment));
  };
  expect_error("not json", "not a JSON object");
  expect_error("{}", "missing field 'pose'");
  expect_error(PoseJson(23), "field 'pose' must be a list of 24");
  expect_error("{\"pose\": 3}", "field 'pose'");
  std::string bad_row = PoseJson(24);
  bad_row.replace(bad_row.find("[0.1, 0, -0.2]"), 14, "[0.1, 0]");
  expect_error(bad_row, "field 'pose[0]'");
  std::string bad_value = PoseJson(24);
  bad_value.replace(bad_value.rfind("-0.2"), 4, "\"x\"");
  expect_error(bad_value, "field 'pose[23]' component 2");
  expect_error(PoseJson(24, ", \"translation\": [1, 2]"), "field 'translation'");
  const absl::StatusOr<BodyPose> missing = ReadPoseFile("/no/such/pose.json", kSmplNumJoints);
  EXPECT_EQ(missing.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(std::string(missing.status().message()), HasSubstr("/no/such/pose.json"));
}

}  // namespace
}  // namespace smd
