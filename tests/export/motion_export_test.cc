// The motion exports (core/export) on a motion the bundled model generated: glTF binary
// (round trip, and the Khronos validator in CI), NPZ, OBJ sequence and BVH (re-imported
// with smd's own BVH reader, its joints where the motion's are).
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include <gtest/gtest.h>
#include <torch/torch.h>

#include "absl/strings/str_cat.h"
#include "core/export/motion_bvh.h"
#include "core/export/motion_export.h"
#include "core/export/motion_gltf.h"
#include "core/export/motion_npz.h"
#include "core/geometry/obj_io.h"
#include "core/motion/bvh.h"
#include "core/motion/bvh_writer.h"
#include "tests/testing/bundled_walk.h"
#include "tests/testing/temp_directory.h"

namespace smd {
namespace {

std::string TempDirectory() {
  static const std::string dir = testing::MakeTempDirectory("smd_export");
  return dir;
}

// "a person walks forward" for a new body, as smd generate finishes it: 40 frames.
const MeshMotion& Walk() {
  static const MeshMotion* motion = [] {
    absl::StatusOr<MeshMotion> m = testing::BundledWalk({});
    EXPECT_TRUE(m.ok()) << m.status();
    return new MeshMotion(m.ok() ? *std::move(m) : MeshMotion{});
  }();
  return *motion;
}

TEST(MotionGlb, RoundTripsVerticesFacesAndFps) {
  const MeshMotion& m = Walk();
  const std::string path = TempDirectory() + "/walk.glb";
  ASSERT_TRUE(WriteMotion(m, path).ok());
  absl::StatusOr<MeshMotion> back = ReadMotionGlb(path);
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(back->fps, m.fps);
  EXPECT_TRUE(back->faces == m.faces);
  ASSERT_EQ(back->vertices.rows(), m.vertices.rows());
  ASSERT_EQ(back->vertices.cols(), m.vertices.cols());
  // Frame f is the base (frame 0) plus its morph target's delta: exact up to rounding.
  EXPECT_LT((back->vertices - m.vertices).cwiseAbs().maxCoeff(), 1e-5f);
}

TEST(MotionGlb, BadInputIsRefusedAndBadFilesAreNamed) {
  MeshMotion empty;
  const absl::Status s = WriteMotionGlb(empty, TempDirectory() + "/empty.glb");
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_FALSE(std::filesystem::exists(TempDirectory() + "/empty.glb"));
  MeshMotion bad_fps = Walk();
  bad_fps.fps = 0;
  EXPECT_EQ(WriteMotionGlb(bad_fps, TempDirectory() + "/fps.glb").code(), absl::StatusCode::kInvalidArgument);

  const std::string path = TempDirectory() + "/corrupt.glb";
  ASSERT_TRUE(WriteMotionGlb(Walk(), path).ok());
  std::filesystem::resize_file(path, 200);  // truncated mid-JSON
  absl::StatusOr<MeshMotion> back = ReadMotionGlb(path);
  ASSERT_FALSE(back.ok());
  EXPECT_NE(back.status().message().find(path), std::string::npos) << back.status();
}

// The Khronos glTF validator (npm package gltf-validator, installed into web/ by
// scripts/install-deps.sh) finds no errors. Required in CI; skipped elsewhere without it.
TEST(MotionGlb, PassesTheKhronosValidator) {
  const std::string web = std::string(SMD_SOURCE_DIR) + "/web";
  if (!std::filesystem::exists(web + "/node_modules/gltf-validator")) {
    if (std::getenv("CI") != nullptr) FAIL() << web << "/node_modules/gltf-validator is missing";
    GTEST_SKIP() << "gltf-validator is not installed (run scripts/install-deps.sh)";
  }
  const std::string path = TempDirectory() + "/validate.glb";
  const std::string report = TempDirectory() + "/validate.txt";
  ASSERT_TRUE(WriteMotionGlb(Walk(), path).ok());
  const std::string command =
      absl::StrCat("node ", web, "/validate-gltf.mjs ", path, " > ", report, " 2>&1");
  const int status = std::system(command.c_str());
  std::ifstream in(report);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::printf("%s", text.c_str());
  ASSERT_TRUE(WIFEXITED(status)) << text;
  EXPECT_EQ(WEXITSTATUS(status), 0) << text;
  EXPECT_NE(text.find("0 errors"), std::string::npos) << text;
}

TEST(MotionNpz, ReadsBackWithTheProjectsReader) {
  const MeshMotion& m = Walk();
  const std::string path = TempDirectory() + "/walk.npz";
  ASSERT_TRUE(WriteMotion(m, path).ok());
  absl::StatusOr<MeshMotion> back = ReadMotionNpz(path);
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(back->fps, m.fps);
  EXPECT_TRUE(back->vertices == m.vertices);
  EXPECT_TRUE(back->joints == m.joints);
  EXPECT_TRUE(back->root_rotation == m.root_rotation);
  EXPECT_TRUE(back->root_translation == m.root_translation);
  EXPECT_TRUE(back->faces == m.faces);
  EXPECT_EQ(back->joint_names, m.joint_names);
}

TEST(MotionObj, OneFilePerFrame) {
  const MeshMotion& m = Walk();
  const std::string dir = TempDirectory() + "/walk_obj";
  ASSERT_TRUE(WriteMotion(m, dir).ok());
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) files += e.path().extension() == ".obj";
  EXPECT_EQ(files, m.num_frames());
  absl::StatusOr<Mesh> last = ReadObj(absl::StrCat(dir, "/frame_", m.num_frames() - 1 < 100 ? "0" : "",
                                                   m.num_frames() - 1, ".obj"));
  ASSERT_TRUE(last.ok()) << last.status();
  const Eigen::Map<const Vertices> expected(m.vertices.row(m.num_frames() - 1).data(), m.num_vertices(), 3);
  EXPECT_LT((last->vertices - expected).cwiseAbs().maxCoeff(), 1e-4f);  // OBJ's decimals
}

TEST(MotionBvh, ReimportedJointsAreWhereTheMotionsAre) {
  const MeshMotion& m = Walk();
  const std::string path = TempDirectory() + "/walk.bvh";
  ASSERT_TRUE(WriteMotion(m, path).ok());
  absl::StatusOr<BvhMotion> bvh = ReadBvh(path);
  ASSERT_TRUE(bvh.ok()) << bvh.status();
  ASSERT_EQ(bvh->num_frames(), m.num_frames());
  EXPECT_NEAR(bvh->fps(), m.fps, 1e-6);
  double worst = 0;
  for (int f = 0; f < m.num_frames(); ++f) {
    const std::vector<Eigen::Vector3d> positions = BvhGlobalPositions(*bvh, f);  // centimetres
    for (int j = 0; j < m.num_joints(); ++j) {
      const int index = bvh->FindJoint(m.joint_names[j]);
      ASSERT_GE(index, 0) << m.joint_names[j];
      const Eigen::Vector3d expected = m.joints.block<1, 3>(f, 3 * j).transpose().cast<double>();
      worst = std::max(worst, (positions[index] / 100.0 - expected).norm());
    }
  }
  std::printf("worst joint distance after a BVH round trip: %.2f mm\n", 1000 * worst);
  EXPECT_LT(worst, 0.01);  // 1 cm
}

TEST(MotionBvh, RotationsAloneAimEveryBone) {
  // Tools that play only the rotations (the bones at their rest lengths) still point
  // every bone where the motion's goes.
  const MeshMotion& m = Walk();
  absl::StatusOr<BvhMotion> bvh = MotionToBvh(m);
  ASSERT_TRUE(bvh.ok()) << bvh.status();
  BvhMotion rigid = *bvh;
  for (const BvhJoint& j : rigid.joints) {
    if (j.parent < 0 || j.end_site) continue;
    for (int c = 0; c < 3; ++c) rigid.values.col(j.first_channel + c).setConstant(j.offset(c));  // X/Y/Zposition
  }
  double worst = 0;
  for (int f = 0; f < m.num_frames(); ++f) {
    const std::vector<Eigen::Vector3d> p = BvhGlobalPositions(rigid, f);
    for (int j = 1; j < m.num_joints(); ++j) {
      const int a = rigid.FindJoint(m.joint_names[m.parents[j]]), b = rigid.FindJoint(m.joint_names[j]);
      const Eigen::Vector3d want = (m.joints.block<1, 3>(f, 3 * j) - m.joints.block<1, 3>(f, 3 * m.parents[j]))
                                       .transpose().cast<double>();
      const double angle = std::acos(std::clamp((p[b] - p[a]).normalized().dot(want.normalized()), -1.0, 1.0));
      worst = std::max(worst, angle);
    }
  }
  std::printf("worst bone direction with rotations only: %.2f degrees\n", worst * 180 / M_PI);
  EXPECT_LT(worst * 180 / M_PI, 5.0);
}

TEST(MotionBvh, RestPoseIsTheBodysTPose) {
  // The skeleton at zero rotations is the body's T-pose: arms out sideways.
  absl::StatusOr<BvhMotion> bvh = MotionToBvh(Walk());
  ASSERT_TRUE(bvh.ok()) << bvh.status();
  const int wrist = bvh->FindJoint("left_wrist"), elbow = bvh->FindJoint("left_elbow");
  ASSERT_GE(wrist, 0);
  ASSERT_GE(elbow, 0);
  const Eigen::Vector3d forearm = bvh->joints[wrist].offset;
  EXPECT_GT(std::abs(forearm.x()), 5 * std::abs(forearm.y())) << forearm.transpose();
}

TEST(MotionBvh, BadSkeletonsAreRefused) {
  MeshMotion m = Walk();
  m.parents[3] = 5;  // a parent after its child
  absl::StatusOr<BvhMotion> bvh = MotionToBvh(m);
  ASSERT_FALSE(bvh.ok());
  EXPECT_NE(bvh.status().message().find("joint 3"), std::string::npos) << bvh.status();
  m = Walk();
  m.joint_names.pop_back();
  EXPECT_EQ(MotionToBvh(m).status().code(), absl::StatusCode::kInvalidArgument);
}

TEST(BvhWriter, FormatThenParseReproducesTheMotion) {
  const std::string text =
      "HIERARCHY\nROOT hip\n{\n  OFFSET 0 90 0\n  CHANNELS 6 Xposition Yposition Zposition "
      "Yrotation Xrotation Zrotation\n  JOINT leg\n  {\n    OFFSET 10 -40 0\n    CHANNELS 3 "
      "Xrotation Zrotation Yrotation\n    End Site\n    {\n      OFFSET 0 -40 0\n    }\n  }\n"
      "  JOINT chest\n  {\n    OFFSET 0 30 0\n    CHANNELS 1 Zrotation\n  }\n}\n"
      "MOTION\nFrames: 2\nFrame Time: 0.05\n1 2 3 10 20 30 40 50 60 70\n"
      "4 5 6 -10 -20 -30 -40 -50 -60 -70\n";
  absl::StatusOr<BvhMotion> a = ParseBvh(text, "inline");
  ASSERT_TRUE(a.ok()) << a.status();
  absl::StatusOr<std::string> formatted = FormatBvh(*a);
  ASSERT_TRUE(formatted.ok()) << formatted.status();
  absl::StatusOr<BvhMotion> b = ParseBvh(*formatted, "formatted");
  ASSERT_TRUE(b.ok()) << b.status() << "\n" << *formatted;
  ASSERT_EQ(a->joints.size(), b->joints.size());
  for (size_t j = 0; j < a->joints.size(); ++j) {
    EXPECT_EQ(a->joints[j].name, b->joints[j].name);
    EXPECT_EQ(a->joints[j].parent, b->joints[j].parent);
    EXPECT_EQ(a->joints[j].channels, b->joints[j].channels);
    EXPECT_LT((a->joints[j].offset - b->joints[j].offset).norm(), 1e-9);
  }
  EXPECT_LT((a->values - b->values).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_NEAR(a->frame_time, b->frame_time, 1e-12);
}

}  // namespace
}  // namespace smd
