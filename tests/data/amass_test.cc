#include "core/data/amass.h"

#include <cmath>
#include <filesystem>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/util/npz.h"
#include "tests/testing/tiny_smpl_body.h"

namespace smd {
namespace {

using ::testing::HasSubstr;
using ::smd::testing::TinySmplBody;

// An SMPL-H-layout AMASS file: 52 joints, root rotation zero, joint 5 rotated about X by
// 0.1 * frame, finger joint 30 by 0.5, trans x = frame (metres, Z-up), 16 betas.
NpzArrays AmassFixture(int frames, double fps = 60) {
  std::vector<double> poses(frames * 52 * 3, 0.0), trans(frames * 3, 0.0);
  for (int f = 0; f < frames; ++f) {
    poses[f * 156 + 3 * 5] = 0.1 * f;
    poses[f * 156 + 3 * 30] = 0.5;
    trans[3 * f] = f;
    trans[3 * f + 1] = 2;
    trans[3 * f + 2] = 3;
  }
  std::vector<float> betas(16, 0.25f);
  NpzArrays arrays;
  arrays["poses"] = MakeNpyArray<double>({frames, 156}, poses);
  arrays["trans"] = MakeNpyArray<double>({frames, 3}, trans);
  arrays["betas"] = MakeNpyArray<float>({16}, betas);
  const double rate[1] = {fps};
  arrays["mocap_framerate"] = MakeNpyArray<double>({}, rate);
  // As AMASS writes it: np.array('female'), a '<U6' scalar.
  arrays["gender"] = MakeNpyStringArray({}, {"female"});
  return arrays;
}

TEST(Amass, ConvertsZUpToYUpAndMapsJoints) {
  AmassOptions options;
  options.fps = 0;  // keep 60 fps
  AmassInfo info;
  absl::StatusOr<MotionClip> clip = ParseAmass(AmassFixture(4), "a.npz", TinySmplBody(), options, &info);
  ASSERT_TRUE(clip.ok()) << clip.status();
  EXPECT_EQ(info.gender, "female");
  EXPECT_EQ(info.source_joints, 52);
  EXPECT_EQ(info.source_shape_size, 16);
  EXPECT_DOUBLE_EQ(clip->fps, 60);
  EXPECT_EQ(clip->num_frames(), 4);
  EXPECT_EQ(clip->num_joints(), 24);
  ASSERT_EQ(clip->shape.size(), 1u);  // the body has one shape component
  EXPECT_FLOAT_EQ(clip->shape[0], 0.25f);
  EXPECT_TRUE(ValidateMotionClip(*clip, 24).ok());
  // Root: -90 degrees about X.
  EXPECT_NEAR(clip->joint_rotations(2, 0), -M_PI / 2, 1e-6);
  EXPECT_NEAR(clip->joint_rotations(2, 1), 0, 1e-6);
  EXPECT_NEAR(clip->joint_rotations(2, 2), 0, 1e-6);
  // Body joints are copied; SMPL's hand joints 22, 23 stay zero (not SMPL-H's fingers).
  EXPECT_NEAR(clip->joint_rotations(2, 3 * 5), 0.2, 1e-6);
  EXPECT_EQ(clip->joint_rotations.block(0, 3 * 22, 4, 6).cwiseAbs().maxCoeff(), 0.0f);
  // Translation: R (J0 + t) - J0 with J0 = (0, 0.95, 0), t = (2, 2, 3) at frame 2.
  EXPECT_NEAR(clip->root_translation(2, 0), 2.0, 1e-5);
  EXPECT_NEAR(clip->root_translation(2, 1), 3.0 - 0.95, 1e-5);
  EXPECT_NEAR(clip->root_translation(2, 2), -(2.0 + 0.95), 1e-5);
}

TEST(Amass, ResamplesToTheTargetRate) {
  AmassOptions options;
  options.fps = 20;
  absl::StatusOr<MotionClip> clip = ParseAmass(AmassFixture(7), "a.npz", TinySmplBody(), options);
  ASSERT_TRUE(clip.ok()) << clip.status();
  EXPECT_DOUBLE_EQ(clip->fps, 20);
  ASSERT_EQ(clip->num_frames(), 3);  // 0.1 s at 20 fps
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(clip->root_translation(k, 0), 3.0 * k, 1e-5);
    EXPECT_NEAR(clip->joint_rotations(k, 3 * 5), 0.3 * k, 1e-5);
  }
}

TEST(Amass, ReadsAFileWrittenInAmassLayout) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / "smd_amass_test" / "CMU" / "02";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "02_01_poses.npz").string();
  ASSERT_TRUE(WriteNpz(path, AmassFixture(10), /*compress=*/true).ok());
  absl::StatusOr<MotionClip> clip = ReadAmassFile(path, TinySmplBody(), AmassOptions{});
  ASSERT_TRUE(clip.ok()) << clip.status();
  EXPECT_EQ(clip->id, "amass/02/02_01_poses");
  EXPECT_EQ(clip->subject, "amass/02");
  EXPECT_EQ(clip->body_model_id, "tiny-smpl");
  EXPECT_EQ(ReadAmassFile((dir / "missing.npz").string(), TinySmplBody(), AmassOptions{})
                .status()
                .code(),
            absl::StatusCode::kNotFound);
}

TEST(Amass, MalformedArraysAreNamed) {
  const BodyModel body = TinySmplBody();
  NpzArrays a = AmassFixture(3);
  a.erase("poses");
  EXPECT_THAT(ParseAmass(a, "x.npz", body, {}).status().message(), HasSubstr("x.npz: missing array 'poses'"));
  a = AmassFixture(3);
  a["trans"] = MakeNpyArray<double>({2, 3}, std::vector<double>(6, 0.0));
  EXPECT_THAT(ParseAmass(a, "x.npz", body, {}).status().message(), HasSubstr("'trans'"));
  a = AmassFixture(3);
  a["poses"] = MakeNpyArray<double>({3, 10}, std::vector<double>(30, 0.0));
  EXPECT_THAT(ParseAmass(a, "x.npz", body, {}).status().message(), HasSubstr("'poses'"));
  a = AmassFixture(3);
  const double zero[1] = {0};
  a["mocap_framerate"] = MakeNpyArray<double>({}, zero);
  EXPECT_THAT(ParseAmass(a, "x.npz", body, {}).status().message(), HasSubstr("mocap_framerate"));
  a = AmassFixture(3);
  std::vector<double> bad(3 * 156, 0.0);
  bad[7] = std::nan("");
  a["poses"] = MakeNpyArray<double>({3, 156}, bad);
  EXPECT_THAT(ParseAmass(a, "x.npz", body, {}).status().message(), HasSubstr("non-finite"));
}

}  // namespace
}  // namespace smd
