#include "core/body/makehuman_import.h"

#include <cmath>
#include <filesystem>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/body/body_model.h"
#include "tests/testing/shared_data.h"

namespace smd {
namespace {

using ::testing::HasSubstr;

double StatureOf(const BodyModel& m, const Eigen::VectorXf& shape) {
  const Eigen::VectorXf v =
      Eigen::Map<const Eigen::VectorXf>(m.v_template.data(), m.v_template.size()) +
      m.shapedirs * shape;
  double lo = 1e9, hi = -1e9;
  for (int i = 0; i < m.num_vertices(); ++i) {
    lo = std::min<double>(lo, v[3 * i + 1]);
    hi = std::max<double>(hi, v[3 * i + 1]);
  }
  return hi - lo;
}

// The import takes a few seconds (hundreds of targets, 300 sampled bodies): run it once.
class MakeHumanImportTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const std::string dir = ::smd::testing::SharedDataDirectory() + "/makehuman";
    if (!std::filesystem::exists(dir + "/3dobjs/base.obj")) return;
    MakeHumanImportOptions options;
    options.asset_dir = dir;
    auto m = ImportMakeHuman(options, &report_);
    status_ = new absl::Status(m.status());
    if (m.ok()) model_ = new BodyModel(*std::move(m));
  }
  void SetUp() override {
    SMD_SHARED_FILE_OR_SKIP(obj, "makehuman/3dobjs/base.obj");
    ASSERT_NE(status_, nullptr);
    ASSERT_TRUE(status_->ok()) << *status_;
  }
  static inline BodyModel* model_ = nullptr;
  static inline absl::Status* status_ = nullptr;
  static inline MakeHumanImportReport report_;
};

TEST_F(MakeHumanImportTest, SizesUnitsAndValidity) {
  const BodyModel& m = *model_;
  EXPECT_EQ(m.num_vertices(), 13380);
  EXPECT_EQ(m.num_joints(), 31);
  EXPECT_EQ(m.num_shape_components(), 12);
  EXPECT_FALSE(m.has_pose_correctives());
  EXPECT_EQ(m.joint_names[0], "Hips");
  EXPECT_EQ(m.parents[0], -1);
  const double stature = StatureOf(m, Eigen::VectorXf::Zero(m.num_shape_components()));
  EXPECT_GT(stature, 1.6);
  EXPECT_LT(stature, 1.8);
  EXPECT_EQ(m.id.rfind("makehuman-cmu_mb-", 0), 0u);
  EXPECT_TRUE(ValidateBodyModel(m).ok()) << ValidateBodyModel(m);
  std::printf("MakeHuman: stature %.3f m, samples %.3f..%.3f m, joint error %.2e m (template), "
              "%.2e m (+-2), mirror error %.2e m, unweighted %d\n",
              stature, report_.min_stature, report_.max_stature,
              report_.max_joint_error_template, report_.max_joint_error_shapes,
              report_.mirror_error, report_.unweighted_vertices);
  for (const ShapeComponent& c : m.shape_components) {
    std::printf("  %s: %s\n", c.name.c_str(), c.description.c_str());
  }
}

TEST_F(MakeHumanImportTest, WeightsAndRegressorRows) {
  const BodyModel& m = *model_;
  EXPECT_GE(m.weights.minCoeff(), 0.0f);
  for (int v = 0; v < m.num_vertices(); ++v) {
    ASSERT_NEAR(m.weights.row(v).sum(), 1.0, 1e-5) << v;
  }
  const Eigen::VectorXf sums = m.j_regressor * Eigen::VectorXf::Ones(m.num_vertices());
  for (int j = 0; j < m.num_joints(); ++j) EXPECT_NEAR(sums[j], 1.0, 1e-4) << m.joint_names[j];
}

TEST_F(MakeHumanImportTest, JointsInsideBodyAndOnCubes) {
  const BodyModel& m = *model_;
  const Eigen::MatrixXf joints = m.j_regressor * m.v_template;
  const Eigen::RowVector3f lo = m.v_template.colwise().minCoeff();
  const Eigen::RowVector3f hi = m.v_template.colwise().maxCoeff();
  for (int j = 0; j < m.num_joints(); ++j) {
    for (int a = 0; a < 3; ++a) {
      EXPECT_GT(joints(j, a), lo[a]) << m.joint_names[j];
      EXPECT_LT(joints(j, a), hi[a]) << m.joint_names[j];
    }
  }
  EXPECT_LT(report_.max_joint_error_template, 1e-4);  // exact by construction
  EXPECT_LT(report_.max_joint_error_shapes, 0.02);    // 2 cm at +-2 std
  // Left is +X (SMPL's convention): the left hand's joint has positive x.
  const int left_hand = static_cast<int>(
      std::find(m.joint_names.begin(), m.joint_names.end(), "LeftHand") - m.joint_names.begin());
  ASSERT_LT(left_hand, m.num_joints());
  EXPECT_GT(joints(left_hand, 0), 0.3f);
}

TEST_F(MakeHumanImportTest, MirrorsAreInvolutionsMatchingReflection) {
  const BodyModel& m = *model_;
  ASSERT_EQ(m.vertex_mirror.size(), 13380u);
  ASSERT_EQ(m.joint_mirror.size(), 31u);
  for (int v = 0; v < m.num_vertices(); ++v) ASSERT_EQ(m.vertex_mirror[m.vertex_mirror[v]], v);
  EXPECT_LT(report_.mirror_error, 5e-3);
  auto index = [&](const char* name) {
    return static_cast<int>(std::find(m.joint_names.begin(), m.joint_names.end(), name) -
                            m.joint_names.begin());
  };
  EXPECT_EQ(m.joint_mirror[index("LeftUpLeg")], index("RightUpLeg"));
  EXPECT_EQ(m.joint_mirror[index("LHipJoint")], index("RHipJoint"));
  EXPECT_EQ(m.joint_mirror[index("Hips")], index("Hips"));
}

TEST_F(MakeHumanImportTest, SomeComponentChangesStatureMonotonically) {
  const BodyModel& m = *model_;
  bool found = false;
  for (int c = 0; c < m.num_shape_components() && !found; ++c) {
    double prev = -1;
    bool monotone = true;
    for (double beta = -2; beta <= 2.001; beta += 0.5) {
      Eigen::VectorXf shape = Eigen::VectorXf::Zero(m.num_shape_components());
      shape[c] = beta;
      const double s = StatureOf(m, shape);
      if (prev >= 0 && s <= prev) monotone = false;
      prev = s;
    }
    Eigen::VectorXf lo = Eigen::VectorXf::Zero(m.num_shape_components()), hi = lo;
    lo[c] = -2;
    hi[c] = 2;
    if (monotone && StatureOf(m, hi) - StatureOf(m, lo) > 0.15) found = true;
  }
  EXPECT_TRUE(found);
}

TEST(ImportMakeHuman, MissingAssetsAreNamed) {
  MakeHumanImportOptions options;
  options.asset_dir = "/nonexistent/makehuman";
  absl::Status s = ImportMakeHuman(options).status();
  EXPECT_EQ(s.code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(std::string(s.message()), HasSubstr("base.obj"));
  options.num_components = 0;
  EXPECT_EQ(ImportMakeHuman(options).status().code(), absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace smd
