#include "core/body/body_forward.h"

#include <cmath>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <torch/torch.h>

#include "tests/testing/synthetic_body.h"

namespace smd {
namespace {

using ::testing::HasSubstr;
using ::smd::testing::MakeSyntheticBody;

constexpr double kPi = 3.14159265358979323846;

BodyModelTensors MakeTensors(const BodyModel& body, c10::ScalarType dtype = torch::kFloat32,
                             c10::Device device = torch::kCPU) {
  absl::StatusOr<BodyModelTensors> tensors = BodyModelTensors::Create(body, device, dtype);
  EXPECT_TRUE(tensors.ok()) << tensors.status();
  return *std::move(tensors);
}

BodyForwardOutput RunForward(const BodyModelTensors& body, const at::Tensor& shape,
                      const at::Tensor& pose, const at::Tensor& translation) {
  absl::StatusOr<BodyForwardOutput> out = body.Forward(shape, pose, translation);
  EXPECT_TRUE(out.ok()) << out.status();
  return *std::move(out);
}

at::Tensor TemplateTensor(const BodyModel& body) {
  return torch::from_blob(const_cast<float*>(body.v_template.data()),
                          {body.num_vertices(), 3}, torch::kFloat32)
      .clone();
}

double MaxAbsDiff(const at::Tensor& a, const at::Tensor& b) {
  return (a - b).abs().max().item<double>();
}

TEST(BodyForward, ZeroShapeAndPoseGiveTheTemplateExactly) {
  const BodyModel body = MakeSyntheticBody();
  const BodyModelTensors tensors = MakeTensors(body);
  const BodyForwardOutput out =
      RunForward(tensors, torch::zeros({2, 4}), torch::zeros({2, 5, 3}), torch::zeros({2, 3}));
  ASSERT_EQ(out.vertices.sizes(), (std::vector<int64_t>{2, body.num_vertices(), 3}));
  ASSERT_EQ(out.joints.sizes(), (std::vector<int64_t>{2, 5, 3}));
  const at::Tensor expected = TemplateTensor(body);
  EXPECT_TRUE(torch::equal(out.vertices[0], expected));
  EXPECT_TRUE(torch::equal(out.vertices[1], expected));
  // Undefined shape and translation mean zero.
  EXPECT_TRUE(torch::equal(RunForward(tensors, {}, torch::zeros({1, 5, 3}), {}).vertices[0], expected));
}

TEST(BodyForward, RestPoseSkinningIsTheIdentity) {
  const BodyModel body = MakeSyntheticBody();
  const BodyModelTensors tensors = MakeTensors(body);
  const at::Tensor beta = torch::tensor({{1.5f, -0.7f, 0.3f, 2.0f}});
  const BodyForwardOutput out = RunForward(tensors, beta, torch::zeros({1, 5, 3}), {});
  // The shaped template computed independently, in Eigen.
  Eigen::VectorXf flat = body.shapedirs * Eigen::Vector4f(1.5f, -0.7f, 0.3f, 2.0f);
  const at::Tensor offsets =
      torch::from_blob(flat.data(), {body.num_vertices(), 3}, torch::kFloat32);
  const at::Tensor shaped = TemplateTensor(body) + offsets;
  EXPECT_LT(MaxAbsDiff(out.vertices[0], shaped), 1e-6);
  // ...and the forward pass's own shape blend, bit for bit: skinning adds exactly nothing.
  const at::Tensor dirs = tensors.shapedirs().view({-1, 4});
  const at::Tensor own = tensors.v_template() + torch::matmul(beta, dirs.t()).view({-1, 3});
  EXPECT_TRUE(torch::equal(out.vertices[0], own));
  // Rest joints are the regressor applied to the shaped template.
  const at::Tensor joints = torch::matmul(tensors.j_regressor(), shaped);
  EXPECT_LT(MaxAbsDiff(out.joints[0], joints), 1e-6);
}

TEST(BodyForward, FewerShapeComponentsUseTheFirstOnes) {
  const BodyModelTensors tensors = MakeTensors(MakeSyntheticBody());
  const at::Tensor pose = (torch::manual_seed(9), 0.3 * torch::randn({1, 5, 3}));
  const at::Tensor short_beta = torch::tensor({{0.8f, -1.2f}});
  const at::Tensor full_beta = torch::tensor({{0.8f, -1.2f, 0.0f, 0.0f}});
  EXPECT_LT(MaxAbsDiff(RunForward(tensors, short_beta, pose, {}).vertices,
                       RunForward(tensors, full_beta, pose, {}).vertices),
            1e-6);
}

TEST(BodyForward, TranslationMovesVerticesAndJoints) {
  const BodyModelTensors tensors = MakeTensors(MakeSyntheticBody());
  torch::manual_seed(1);
  const at::Tensor pose = 0.5 * torch::randn({1, 5, 3});
  const at::Tensor t = torch::tensor({{0.1f, -2.0f, 3.0f}});
  const BodyForwardOutput moved = RunForward(tensors, {}, pose, t);
  const BodyForwardOutput still = RunForward(tensors, {}, pose, {});
  EXPECT_LT(MaxAbsDiff(moved.vertices - still.vertices, t.unsqueeze(1).expand_as(still.vertices)),
            1e-5);
  EXPECT_LT(MaxAbsDiff(moved.joints - still.joints, t.unsqueeze(1).expand_as(still.joints)), 1e-5);
}

TEST(BodyForward, BatchedEqualsPerItem) {
  const BodyModelTensors tensors = MakeTensors(MakeSyntheticBody());
  torch::manual_seed(2);
  const int64_t b = 4;
  const at::Tensor shape = torch::randn({b, 4});
  const at::Tensor pose = 0.6 * torch::randn({b, 5, 3});
  const at::Tensor translation = torch::randn({b, 3});
  const BodyForwardOutput batched = RunForward(tensors, shape, pose, translation);
  for (int64_t i = 0; i < b; ++i) {
    const BodyForwardOutput single = RunForward(tensors, shape.narrow(0, i, 1), pose.narrow(0, i, 1),
                                         translation.narrow(0, i, 1));
    EXPECT_LT(MaxAbsDiff(batched.vertices[i], single.vertices[0]), 1e-5) << i;
    EXPECT_LT(MaxAbsDiff(batched.joints[i], single.joints[0]), 1e-5) << i;
  }
}

TEST(BodyForward, NinetyDegreeJointRotationMovesItsChild) {
  const BodyModelTensors tensors = MakeTensors(MakeSyntheticBody({.pose_correctives = false}));
  const at::Tensor rest = RunForward(tensors, {}, torch::zeros({1, 5, 3}), {}).joints[0];
  // Rotate joint 2 (left_arm) by +90 degrees about +Z: its child, joint 4, turns about it.
  at::Tensor pose = torch::zeros({1, 5, 3});
  pose[0][2][2] = static_cast<float>(kPi / 2);
  const at::Tensor posed = RunForward(tensors, {}, pose, {}).joints[0];
  const at::Tensor bone = rest[4] - rest[2];
  // Rz(90): (x, y, z) -> (-y, x, z).
  const at::Tensor expected =
      rest[2] + torch::stack({-bone[1], bone[0], bone[2]});
  EXPECT_LT(MaxAbsDiff(posed[4], expected), 1e-6);
  // Joints that are not descendants of joint 2 (and joint 2 itself) stay put.
  for (int k : {0, 1, 2, 3}) EXPECT_LT(MaxAbsDiff(posed[k], rest[k]), 1e-6) << k;

  // Rotating the root turns the whole body about the root joint.
  at::Tensor root_pose = torch::zeros({1, 5, 3});
  root_pose[0][0][2] = static_cast<float>(kPi / 2);
  const at::Tensor turned = RunForward(tensors, {}, root_pose, {}).joints[0];
  for (int k = 1; k < 5; ++k) {
    const at::Tensor d = rest[k] - rest[0];
    EXPECT_LT(MaxAbsDiff(turned[k], rest[0] + torch::stack({-d[1], d[0], d[2]})), 1e-6) << k;
  }
}

TEST(BodyForward, PoseCorrectivesFollowNonRootRotations) {
  BodyModel with = MakeSyntheticBody();
  BodyModel without = with;
  without.posedirs.resize(0, 0);
  const BodyModelTensors a = MakeTensors(with), b = MakeTensors(without);
  at::Tensor pose = torch::zeros({1, 5, 3});
  pose[0][0][1] = 0.7f;  // the root's rotation does not drive correctives
  EXPECT_LT(MaxAbsDiff(RunForward(a, {}, pose, {}).vertices, RunForward(b, {}, pose, {}).vertices), 1e-6);
  pose[0][3][0] = 0.7f;
  EXPECT_GT(MaxAbsDiff(RunForward(a, {}, pose, {}).vertices, RunForward(b, {}, pose, {}).vertices), 1e-4);
}

// Central differences of a scalar function of the outputs against autograd, in double.
void CheckGradients(const at::Tensor& pose_value) {
  const BodyModelTensors tensors = MakeTensors(MakeSyntheticBody(), torch::kFloat64);
  torch::manual_seed(3);
  const auto f64 = torch::TensorOptions().dtype(torch::kFloat64);
  const at::Tensor vertex_weights = torch::randn({1, tensors.num_vertices(), 3}, f64);
  const at::Tensor joint_weights = torch::randn({1, 5, 3}, f64);
  const auto loss = [&](const at::Tensor& shape, const at::Tensor& pose) {
    const BodyForwardOutput out = RunForward(tensors, shape, pose, {});
    return (out.vertices * vertex_weights).sum() + (out.joints * joint_weights).sum();
  };
  const at::Tensor shape = torch::tensor({{0.5, -1.0, 0.25, 1.5}}, f64).requires_grad_(true);
  const at::Tensor pose = pose_value.to(torch::kFloat64).clone().requires_grad_(true);
  loss(shape, pose).backward();
  const at::Tensor shape_grad = shape.grad(), pose_grad = pose.grad();
  ASSERT_TRUE(shape_grad.defined() && pose_grad.defined());

  torch::NoGradGuard no_grad;
  const double h = 1e-6;
  const auto check = [&](const at::Tensor& param, const at::Tensor& grad, const char* name) {
    const at::Tensor flat = param.detach().clone().view(-1);
    const at::Tensor flat_grad = grad.view(-1);
    for (int64_t i = 0; i < flat.numel(); ++i) {
      const at::Tensor plus = flat.clone(), minus = flat.clone();
      plus[i] += h;
      minus[i] -= h;
      const bool is_shape = param.dim() == 2;
      const at::Tensor s_plus = is_shape ? plus.view_as(param) : shape.detach();
      const at::Tensor s_minus = is_shape ? minus.view_as(param) : shape.detach();
      const at::Tensor p_plus = is_shape ? pose.detach() : plus.view_as(param);
      const at::Tensor p_minus = is_shape ? pose.detach() : minus.view_as(param);
      const double numeric =
          (loss(s_plus, p_plus).item<double>() - loss(s_minus, p_minus).item<double>()) /
          (2 * h);
      const double analytic = flat_grad[i].item<double>();
      EXPECT_NEAR(analytic, numeric, 1e-4 * std::max(1.0, std::abs(numeric)))
          << name << "[" << i << "]";
    }
  };
  check(shape, shape_grad, "shape");
  check(pose, pose_grad, "pose");
}

TEST(BodyForward, GradientsMatchFiniteDifferences) {
  torch::manual_seed(4);
  CheckGradients(0.8 * torch::randn({1, 5, 3}));
}

TEST(BodyForward, GradientsMatchFiniteDifferencesAtZeroAngles) {
  // Joint 1 and 3 exactly at zero angle: the Taylor branch of Rodrigues' formula.
  torch::manual_seed(5);
  at::Tensor pose = 0.8 * torch::randn({1, 5, 3});
  pose[0][1].zero_();
  pose[0][3].zero_();
  CheckGradients(pose);
}

TEST(BodyForward, RejectsBadArguments) {
  const BodyModelTensors tensors = MakeTensors(MakeSyntheticBody());
  const auto expect_error = [&](const at::Tensor& shape, const at::Tensor& pose,
                                const at::Tensor& translation, const std::string& fragment) {
    const absl::StatusOr<BodyForwardOutput> out = tensors.Forward(shape, pose, translation);
    ASSERT_FALSE(out.ok());
    EXPECT_EQ(out.status().code(), absl::StatusCode::kInvalidArgument);
    EXPECT_THAT(std::string(out.status().message()), HasSubstr(fragment));
  };
  expect_error({}, torch::zeros({2, 4, 3}), {}, "pose must be [B, J = 5, 3]");
  expect_error({}, {}, {}, "pose must be");
  expect_error(torch::zeros({2, 5}), torch::zeros({2, 5, 3}), {}, "shape must be [B = 2, S' <= 4]");
  expect_error(torch::zeros({1, 2}), torch::zeros({2, 5, 3}), {}, "shape must be");
  expect_error({}, torch::zeros({2, 5, 3}), torch::zeros({2, 2}), "translation must be [B = 2, 3]");
  expect_error({}, torch::zeros({2, 5, 3}, torch::kFloat64), {}, "pose has dtype Double");
}

TEST(AxisAngleToMatrix, IsARotation) {
  torch::manual_seed(6);
  const at::Tensor r = torch::randn({10, 3}, torch::kFloat64);
  absl::StatusOr<at::Tensor> m = AxisAngleToMatrix(r);
  ASSERT_TRUE(m.ok()) << m.status();
  const at::Tensor eye = torch::eye(3, torch::kFloat64).expand({10, 3, 3});
  EXPECT_LT(MaxAbsDiff(torch::matmul(*m, m->transpose(1, 2)), eye), 1e-12);
  EXPECT_LT(MaxAbsDiff(torch::linalg_det(*m), torch::ones({10}, torch::kFloat64)), 1e-12);
  // The axis is fixed by its own rotation.
  EXPECT_LT(MaxAbsDiff(torch::matmul(*m, r.unsqueeze(-1)).squeeze(-1), r), 1e-12);
  // 90 degrees about +X: +Y goes to +Z.
  absl::StatusOr<at::Tensor> rx = AxisAngleToMatrix(torch::tensor({kPi / 2, 0.0, 0.0}, torch::kFloat64));
  ASSERT_TRUE(rx.ok());
  EXPECT_LT(MaxAbsDiff(torch::matmul(*rx, torch::tensor({0.0, 1.0, 0.0}, torch::kFloat64)),
                       torch::tensor({0.0, 0.0, 1.0}, torch::kFloat64)),
            1e-12);
  EXPECT_FALSE(AxisAngleToMatrix(torch::zeros({4, 2})).ok());
}

TEST(PoseVertices, MatchesForward) {
  const BodyModelTensors tensors = MakeTensors(MakeSyntheticBody());
  BodyPose pose = TPose(/*num_joints=*/5);
  pose.rotations(2, 1) = 0.4f;
  pose.rotations(4, 0) = -0.3f;
  pose.translation = Eigen::Vector3f(0.1f, 0.2f, 0.3f);
  const Eigen::VectorXf beta = Eigen::Vector2f(0.5f, -1.0f);
  absl::StatusOr<Vertices> vertices = PoseVertices(tensors, beta, pose);
  ASSERT_TRUE(vertices.ok()) << vertices.status();
  const at::Tensor expected =
      RunForward(tensors, torch::tensor({{0.5f, -1.0f}}),
                 torch::from_blob(pose.rotations.data(), {1, 5, 3}, torch::kFloat32),
                 torch::tensor({{0.1f, 0.2f, 0.3f}}))
          .vertices[0];
  const at::Tensor got =
      torch::from_blob(vertices->data(), {tensors.num_vertices(), 3}, torch::kFloat32);
  EXPECT_TRUE(torch::equal(got, expected));
  EXPECT_FALSE(PoseVertices(tensors, beta, TPose(/*num_joints=*/24)).ok());
}

// CTest label "cuda" (tests/cuda_labels.cmake): skipped where no CUDA device is present.
TEST(BodyForwardGpu, CudaMatchesCpu) {
  if (!torch::cuda::is_available()) {
    GTEST_SKIP() << "no CUDA device: this test compares the body forward on CUDA with the CPU "
                    "(ctest -L cuda on a GPU machine)";
  }
  const BodyModel body = MakeSyntheticBody();
  const BodyModelTensors cpu = MakeTensors(body);
  const BodyModelTensors gpu = MakeTensors(body, torch::kFloat32, torch::kCUDA);
  torch::manual_seed(7);
  const at::Tensor shape = torch::randn({3, 4}), pose = torch::randn({3, 5, 3});
  const at::Tensor translation = torch::randn({3, 3});
  const BodyForwardOutput a = RunForward(cpu, shape, pose, translation);
  const BodyForwardOutput b =
      RunForward(gpu, shape.to(torch::kCUDA), pose.to(torch::kCUDA), translation.to(torch::kCUDA));
  EXPECT_LT(MaxAbsDiff(a.vertices, b.vertices.cpu()), 1e-4);
  EXPECT_LT(MaxAbsDiff(a.joints, b.joints.cpu()), 1e-4);
}

}  // namespace
}  // namespace smd
