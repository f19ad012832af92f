#include "core/body/body_model.h"

#include <cmath>
#include <limits>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/body/procedural_body.h"
#include "tests/testing/synthetic_body.h"

namespace smd {
namespace {

using ::testing::HasSubstr;
using ::smd::testing::MakeSyntheticBody;

void ExpectInvalid(const BodyModel& body, const std::string& fragment) {
  const absl::Status s = ValidateBodyModel(body);
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument) << s;
  EXPECT_THAT(std::string(s.message()), HasSubstr(fragment));
}

TEST(ValidateBodyModel, AcceptsSyntheticBody) {
  EXPECT_TRUE(ValidateBodyModel(MakeSyntheticBody()).ok());
  EXPECT_TRUE(ValidateBodyModel(MakeSyntheticBody({.pose_correctives = false})).ok());
  EXPECT_TRUE(ValidateBodyModel(MakeSyntheticBody({.mirrors = false})).ok());
  EXPECT_TRUE(ValidateBodyModel(MakeSyntheticBody({.num_shape_components = 0})).ok());
}

TEST(ValidateBodyModel, SyntheticBodyMirrorIsReflection) {
  const BodyModel body = MakeSyntheticBody();
  for (int v = 0; v < body.num_vertices(); ++v) {
    const int m = body.vertex_mirror[v];
    EXPECT_NEAR(body.v_template(m, 0), -body.v_template(v, 0), 1e-5);
    EXPECT_NEAR(body.v_template(m, 1), body.v_template(v, 1), 1e-5);
    EXPECT_NEAR(body.v_template(m, 2), body.v_template(v, 2), 1e-5);
  }
}

TEST(ValidateBodyModel, RejectsWeightRowNotSummingToOne) {
  BodyModel body = MakeSyntheticBody();
  body.weights.row(12) *= 0.93f;
  ExpectInvalid(body, "weights row 12 sums to 0.93");
}

TEST(ValidateBodyModel, RejectsNegativeWeight) {
  BodyModel body = MakeSyntheticBody();
  body.weights(5, 0) -= 0.5f;  // the row still sums to 1
  body.weights(5, 1) += 0.5f;
  ASSERT_LT(body.weights(5, 0), 0.0f);
  ExpectInvalid(body, "weights row 5 has a negative weight");
}

TEST(ValidateBodyModel, RejectsWrongWeightShape) {
  BodyModel body = MakeSyntheticBody();
  body.weights.conservativeResize(body.num_vertices(), body.num_joints() - 1);
  ExpectInvalid(body, "weights is [162, 4]");
}

TEST(ValidateBodyModel, RejectsParentsOutOfOrder) {
  BodyModel body = MakeSyntheticBody();
  body.parents[2] = 3;
  ExpectInvalid(body, "parents[2] = 3 is not topologically ordered");
  body = MakeSyntheticBody();
  body.parents[0] = 0;
  ExpectInvalid(body, "parents[0]");
}

TEST(ValidateBodyModel, RejectsMirrorThatIsNotAnInvolution) {
  BodyModel body = MakeSyntheticBody();
  body.joint_mirror = {0, 1, 3, 4, 2};
  ExpectInvalid(body, "joint_mirror is not an involution");
  body = MakeSyntheticBody();
  body.vertex_mirror[0] = 1;  // a 3-cycle 0 -> 1 -> 2 -> 0
  body.vertex_mirror[1] = 2;
  body.vertex_mirror[2] = 0;
  ExpectInvalid(body, "vertex_mirror is not an involution");
  body = MakeSyntheticBody();
  body.vertex_mirror.pop_back();
  ExpectInvalid(body, "vertex_mirror has 161 entries, expected 162");
  body = MakeSyntheticBody();
  body.joint_mirror[1] = 9;
  ExpectInvalid(body, "joint_mirror[1] = 9 is out of range");
}

TEST(ValidateBodyModel, RejectsNonFiniteValues) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  BodyModel body = MakeSyntheticBody();
  body.v_template(3, 1) = nan;
  ExpectInvalid(body, "v_template (3, 1) is not finite");
  body = MakeSyntheticBody();
  body.shapedirs(10, 2) = std::numeric_limits<float>::infinity();
  ExpectInvalid(body, "shapedirs (10, 2) is not finite");
  body = MakeSyntheticBody();
  body.posedirs(0, 0) = nan;
  ExpectInvalid(body, "posedirs (0, 0) is not finite");
  body = MakeSyntheticBody();
  body.weights(7, 2) = nan;
  ExpectInvalid(body, "weights (7, 2) is not finite");
  body = MakeSyntheticBody();
  body.j_regressor.valuePtr()[0] = nan;
  ExpectInvalid(body, "j_regressor (0, ");
}

TEST(ValidateBodyModel, RejectsRegressorProblems) {
  BodyModel body = MakeSyntheticBody();
  body.j_regressor.valuePtr()[0] *= 2.0f;  // row 0's first entry
  ExpectInvalid(body, "j_regressor row 0 sums to");
  body = MakeSyntheticBody();
  body.j_regressor.resize(body.num_joints(), body.num_vertices() + 1);
  ExpectInvalid(body, "j_regressor is [5, 163]");
}

TEST(ValidateBodyModel, RejectsSizeMismatches) {
  BodyModel body = MakeSyntheticBody();
  body.shapedirs.conservativeResize(body.shapedirs.rows() - 3, Eigen::NoChange);
  ExpectInvalid(body, "shapedirs has 483 rows, expected 3 * N = 486");
  body = MakeSyntheticBody();
  body.posedirs.conservativeResize(Eigen::NoChange, 9);
  ExpectInvalid(body, "posedirs is [486, 9]");
  body = MakeSyntheticBody();
  body.shape_components.pop_back();
  ExpectInvalid(body, "shape_components has 3 entries but shapedirs has 4 columns");
  body = MakeSyntheticBody();
  body.joint_names.push_back("extra");
  ExpectInvalid(body, "joint_names has 6 entries");
  body = MakeSyntheticBody();
  body.faces(4, 2) = body.num_vertices();
  ExpectInvalid(body, "faces row 4 index 162 is out of range");
  body = MakeSyntheticBody();
  body.v_template.resize(0, 3);
  ExpectInvalid(body, "v_template is empty");
}

TEST(ValidateBodyModel, RejectsBadShapeComponents) {
  BodyModel body = MakeSyntheticBody();
  body.shape_components[1].name = "c0";
  ExpectInvalid(body, "shape_components[1] repeats the name 'c0'");
  body = MakeSyntheticBody();
  body.shape_components[2].min_value = 3.0f;
  ExpectInvalid(body, "shape_components[2] ('c2') has range [3, 2]");
}

TEST(ValidateBodyModel, AcceptsProceduralBody) {
  absl::StatusOr<BodyModel> body = BuildProceduralBody();
  ASSERT_TRUE(body.ok()) << body.status();
  EXPECT_TRUE(ValidateBodyModel(*body).ok()) << ValidateBodyModel(*body);
}

}  // namespace
}  // namespace smd
