#include "core/body/smpl_import.h"

#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/body/body_model.h"
#include "absl/strings/str_cat.h"
#include "core/util/npz.h"

namespace smd {
namespace {

using ::testing::HasSubstr;

struct FakeSmpl {
  int joints = 4;
  int half = 25;  // vertices with x > 0; the file has 2 * half, mirrored pairs adjacent
  int betas = 3;
  bool posedirs = true;
  bool int64_root_minus_one = false;  // kintree as int64 with -1, as some conversions do
};

// A small model in SMPL's npz layout, float64 like the official files: a symmetric point
// cloud, a chain skeleton, weights and regressor rows summing to 1.
NpzArrays MakeSmplArrays(const FakeSmpl& p) {
  const int n = 2 * p.half, j = p.joints, s = p.betas, pc = 9 * (j - 1);
  std::vector<double> v(n * 3), sd(n * 3 * s), pd(n * 3 * pc), jr(j * n, 0.0), w(n * j, 0.0);
  for (int i = 0; i < p.half; ++i) {
    const double x = 0.05 + 0.01 * i, y = 0.1 * i, z = 0.02 * (i % 5);
    for (int side = 0; side < 2; ++side) {
      const int vi = 2 * i + side;
      v[vi * 3 + 0] = side == 0 ? x : -x;
      v[vi * 3 + 1] = y;
      v[vi * 3 + 2] = z;
    }
  }
  for (int k = 0; k < n * 3 * s; ++k) sd[k] = 1e-3 * std::sin(0.37 * k);
  for (int k = 0; k < n * 3 * pc; ++k) pd[k] = 1e-4 * std::cos(0.11 * k);
  for (int r = 0; r < j; ++r) {
    // Two vertices per joint, weights 0.25 and 0.75; the rest exact zeros.
    jr[r * n + (2 * r) % n] = 0.25;
    jr[r * n + (2 * r + 7) % n] = 0.75;
  }
  for (int vi = 0; vi < n; ++vi) {
    const int a = vi % j, b = (vi + 1) % j;
    w[vi * j + a] = 0.6;
    w[vi * j + b] += 0.4;
  }
  std::vector<int64_t> kt64(2 * j);
  std::vector<uint32_t> kt32(2 * j);
  for (int c = 0; c < j; ++c) {
    const int parent = c == 0 ? -1 : (c - 1) / 2;
    kt64[c] = parent;
    kt32[c] = c == 0 ? 4294967295u : static_cast<uint32_t>(parent);
    kt64[j + c] = kt32[j + c] = c;
  }
  std::vector<uint32_t> f;
  for (int i = 0; i + 1 < p.half; ++i) {
    // A strip joining consecutive mirrored pairs.
    f.insert(f.end(), {uint32_t(2 * i), uint32_t(2 * i + 2), uint32_t(2 * i + 1)});
    f.insert(f.end(), {uint32_t(2 * i + 1), uint32_t(2 * i + 2), uint32_t(2 * i + 3)});
  }
  NpzArrays a;
  a["v_template"] = MakeNpyArray<double>({n, 3}, v);
  a["shapedirs"] = MakeNpyArray<double>({n, 3, s}, sd);
  if (p.posedirs) a["posedirs"] = MakeNpyArray<double>({n, 3, pc}, pd);
  a["J_regressor"] = MakeNpyArray<double>({j, n}, jr);
  a["weights"] = MakeNpyArray<double>({n, j}, w);
  a["kintree_table"] = p.int64_root_minus_one ? MakeNpyArray<int64_t>({2, j}, kt64)
                                              : MakeNpyArray<uint32_t>({2, j}, kt32);
  a["f"] = MakeNpyArray<uint32_t>({static_cast<int64_t>(f.size() / 3), 3}, f);
  a["hands_components"] = MakeNpyArray<float>({1}, std::vector<float>{0});  // ignored
  return a;
}

std::string TempPath(const std::string& name) {
  return ::testing::TempDir() + "/smpl_import_test_" + std::to_string(getpid()) + "_" + name;
}

TEST(ImportSmplNpz, FieldsEqualTheFile) {
  const FakeSmpl p;
  const NpzArrays arrays = MakeSmplArrays(p);
  const std::string path = TempPath("four.npz");
  ASSERT_TRUE(WriteNpz(path, arrays, /*compress=*/true).ok());
  auto model = ImportSmplNpz(path, {});
  std::filesystem::remove(path);
  ASSERT_TRUE(model.ok()) << model.status();
  const int n = 50, j = 4;
  ASSERT_EQ(model->num_vertices(), n);
  ASSERT_EQ(model->num_joints(), j);
  ASSERT_EQ(model->num_shape_components(), p.betas);

  const std::vector<double> v = arrays.at("v_template").ToDouble();
  const std::vector<double> sd = arrays.at("shapedirs").ToDouble();
  const std::vector<double> pd = arrays.at("posedirs").ToDouble();
  const std::vector<double> jr = arrays.at("J_regressor").ToDouble();
  const std::vector<double> w = arrays.at("weights").ToDouble();
  const std::vector<int64_t> f = arrays.at("f").ToInt64();
  for (int i = 0; i < n; ++i) {
    for (int a = 0; a < 3; ++a) {
      EXPECT_FLOAT_EQ(model->v_template(i, a), v[i * 3 + a]);
      for (int s = 0; s < p.betas; ++s) {
        EXPECT_FLOAT_EQ(model->shapedirs(3 * i + a, s), sd[(i * 3 + a) * p.betas + s]);
      }
    }
  }
  ASSERT_EQ(model->posedirs.rows(), n * 3);
  ASSERT_EQ(model->posedirs.cols(), 27);
  for (int r = 0; r < n * 3; ++r) {
    for (int c = 0; c < 27; ++c) EXPECT_FLOAT_EQ(model->posedirs(r, c), pd[r * 27 + c]);
  }
  EXPECT_EQ(model->j_regressor.nonZeros(), 2 * j);  // exact zeros dropped
  for (int r = 0; r < j; ++r) {
    for (int c = 0; c < n; ++c) EXPECT_FLOAT_EQ(model->j_regressor.coeff(r, c), jr[r * n + c]);
  }
  for (int r = 0; r < n; ++r) {
    for (int c = 0; c < j; ++c) EXPECT_FLOAT_EQ(model->weights(r, c), w[r * j + c]);
  }
  ASSERT_EQ(model->faces.rows() * 3, static_cast<int64_t>(f.size()));
  for (size_t i = 0; i < f.size(); ++i) EXPECT_EQ(model->faces.data()[i], f[i]);
  EXPECT_EQ(model->parents, (std::vector<int>{-1, 0, 0, 1}));
  EXPECT_EQ(model->joint_names, (std::vector<std::string>{"joint0", "joint1", "joint2", "joint3"}));
  EXPECT_TRUE(model->joint_mirror.empty());
  ASSERT_EQ(model->vertex_mirror.size(), 50u);
  for (int i = 0; i < n; ++i) EXPECT_EQ(model->vertex_mirror[i], i ^ 1);
  EXPECT_EQ(model->id.rfind("smpl-like-", 0), 0u) << model->id;
  EXPECT_EQ(model->shape_components[0].name, "beta0");
  EXPECT_TRUE(ValidateBodyModel(*model).ok()) << ValidateBodyModel(*model);
}

TEST(ImportSmplNpz, SmplJointNamesAndMirror) {
  const NpzArrays arrays = MakeSmplArrays({.joints = 24, .int64_root_minus_one = true});
  auto model = ImportSmplArrays(arrays, "smpl24", {});
  ASSERT_TRUE(model.ok()) << model.status();
  ASSERT_EQ(model->joint_names.size(), 24u);
  EXPECT_EQ(model->joint_names[0], "pelvis");
  EXPECT_EQ(model->joint_names[1], "left_hip");
  EXPECT_EQ(model->joint_names[15], "head");
  EXPECT_EQ(model->joint_names[23], "right_hand");
  ASSERT_EQ(model->joint_mirror.size(), 24u);
  EXPECT_EQ(model->joint_mirror[1], 2);
  EXPECT_EQ(model->joint_mirror[0], 0);
  EXPECT_EQ(model->joint_mirror[22], 23);
  EXPECT_EQ(model->id.rfind("smpl-", 0), 0u);
  EXPECT_EQ(model->posedirs.cols(), 9 * 23);
  EXPECT_TRUE(ValidateBodyModel(*model).ok()) << ValidateBodyModel(*model);

  EXPECT_EQ(SmplJointNames(SmplFamily::kSmplH).size(), 52u);
  EXPECT_EQ(SmplJointNames(SmplFamily::kSmplH)[22], "left_index1");
  EXPECT_EQ(SmplJointNames(SmplFamily::kSmplH)[51], "right_thumb3");
  EXPECT_EQ(SmplJointNames(SmplFamily::kSmplX)[22], "jaw");
  EXPECT_EQ(SmplJointNames(SmplFamily::kSmplX)[54], "right_thumb3");
}

TEST(ImportSmplNpz, SmplXKeepsShapeColumnsOnly) {
  const NpzArrays arrays = MakeSmplArrays({.joints = 55, .betas = 20, .posedirs = false});
  auto model = ImportSmplArrays(arrays, "smplx", {});
  ASSERT_TRUE(model.ok()) << model.status();
  EXPECT_EQ(model->num_shape_components(), 10);  // 10 shape + 10 expression in SMPL-X 1.0
  EXPECT_FALSE(model->has_pose_correctives());
  EXPECT_EQ(model->joint_names[23], "left_eye");
  EXPECT_EQ(model->joint_mirror[23], 24);
  EXPECT_EQ(model->id.rfind("smplx-", 0), 0u);
  EXPECT_TRUE(ValidateBodyModel(*model).ok()) << ValidateBodyModel(*model);

  auto all = ImportSmplArrays(arrays, "smplx", {.num_betas = 20});
  ASSERT_TRUE(all.ok());
  EXPECT_EQ(all->num_shape_components(), 20);
  absl::Status too_many = ImportSmplArrays(arrays, "smplx", {.num_betas = 21}).status();
  EXPECT_THAT(too_many.message(), HasSubstr("'shapedirs'"));
}

TEST(ImportSmplNpz, MissingOrMisshapenArraysAreNamed) {
  for (const char* name : {"v_template", "shapedirs", "J_regressor", "weights", "kintree_table", "f"}) {
    NpzArrays arrays = MakeSmplArrays({});
    arrays.erase(name);
    absl::Status s = ImportSmplArrays(arrays, "m.npz", {}).status();
    EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument) << name;
    EXPECT_THAT(s.message(), HasSubstr(absl::StrCat("'", name, "'"))) << s;
    EXPECT_THAT(s.message(), HasSubstr("missing"));
    EXPECT_THAT(s.message(), HasSubstr("m.npz"));
  }
  {
    NpzArrays arrays = MakeSmplArrays({});
    arrays["weights"] = MakeNpyArray<double>({50, 3}, std::vector<double>(150, 1.0 / 3));
    absl::Status s = ImportSmplArrays(arrays, "m.npz", {}).status();
    EXPECT_THAT(s.message(), HasSubstr("'weights' has shape [50, 3], expected [50, 4]"));
  }
  {
    NpzArrays arrays = MakeSmplArrays({});
    arrays["posedirs"] = MakeNpyArray<double>({50, 3, 9}, std::vector<double>(50 * 27, 0.0));
    EXPECT_THAT(ImportSmplArrays(arrays, "m.npz", {}).status().message(), HasSubstr("'posedirs'"));
    // ...unless pose correctives are not wanted.
    EXPECT_TRUE(ImportSmplArrays(arrays, "m.npz", {.pose_correctives = false}).ok());
  }
  {
    NpzArrays arrays = MakeSmplArrays({});
    std::vector<uint32_t> kt = {4294967295u, 0, 3, 1, 0, 1, 2, 3};  // joint 2's parent is 3
    arrays["kintree_table"] = MakeNpyArray<uint32_t>({2, 4}, kt);
    EXPECT_THAT(ImportSmplArrays(arrays, "m.npz", {}).status().message(),
                HasSubstr("'kintree_table'"));
  }
  {
    NpzArrays arrays = MakeSmplArrays({});
    arrays["f"] = MakeNpyArray<uint32_t>({1, 3}, std::vector<uint32_t>{0, 1, 50});
    EXPECT_THAT(ImportSmplArrays(arrays, "m.npz", {}).status().message(), HasSubstr("'f'"));
  }
  EXPECT_EQ(ImportSmplNpz("/nonexistent/SMPL_NEUTRAL.npz", {}).status().code(),
            absl::StatusCode::kNotFound);
}

}  // namespace
}  // namespace smd
