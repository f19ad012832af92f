#include "core/body/body_forward.h"

#include <cstring>
#include <string>

#include <torch/torch.h>

#include "absl/strings/str_cat.h"
#include "core/util/status_macros.h"
#include "core/util/torch_status.h"

namespace smd {
namespace {

// Below this squared angle (radians^2, i.e. |r| < 1e-3 rad) Rodrigues' coefficients come
// from their Taylor series: the next terms (theta^4 / 120 and theta^4 / 720) are < 1e-14,
// and sin(theta) / theta, whose derivative is 0/0 at theta = 0, is never evaluated there.
constexpr double kSmallAngleSquared = 1e-6;

std::string SizesString(const at::Tensor& t) {
  return t.defined() ? c10::str(t.sizes()) : std::string("undefined");
}

// [..., 3] -> [..., 3, 3] cross-product matrices [v]_x.
at::Tensor Skew(const at::Tensor& v) {
  const at::Tensor x = v.select(-1, 0), y = v.select(-1, 1), z = v.select(-1, 2);
  const at::Tensor o = torch::zeros_like(x);
  std::vector<int64_t> shape(v.sizes().begin(), v.sizes().end() - 1);
  shape.push_back(3);
  shape.push_back(3);
  return torch::stack({o, -z, y, z, o, -x, -y, x, o}, -1).view(shape);
}

// R = I + a K + b K^2 with K = [r]_x, a = sin(theta) / theta, b = (1 - cos theta) / theta^2
// written as 2 sin^2(theta / 2) / theta^2, which keeps float32 accuracy at small angles
// (1 - cos theta loses all digits below theta ~ 3e-4).
at::Tensor Rodrigues(const at::Tensor& r) {
  const at::Tensor theta2 = (r * r).sum(-1, /*keepdim=*/true).unsqueeze(-1);  // [..., 1, 1]
  const at::Tensor small = theta2 < kSmallAngleSquared;
  // Where the angle is small the exact branch is discarded, but autograd still
  // differentiates it, so it must be finite there too: evaluate it at theta = 1.
  const at::Tensor safe2 = torch::where(small, torch::ones_like(theta2), theta2);
  const at::Tensor theta = torch::sqrt(safe2);
  const at::Tensor half_sin = torch::sin(0.5 * theta);
  const at::Tensor a = torch::where(small, 1.0 - theta2 / 6.0, torch::sin(theta) / theta);
  const at::Tensor b = torch::where(small, 0.5 - theta2 / 24.0, 2.0 * half_sin * half_sin / safe2);
  const at::Tensor k = Skew(r);
  const at::Tensor eye = torch::eye(3, r.options());
  return eye + a * k + b * torch::matmul(k, k);
}

absl::Status CheckTensor(const at::Tensor& t, absl::string_view name, absl::string_view expected,
                         bool shape_ok, const BodyModelTensors& body) {
  if (!shape_ok) {
    return absl::InvalidArgumentError(absl::StrCat("body forward: ", name, " must be ", expected,
                                                   ", got ", SizesString(t)));
  }
  if (t.scalar_type() != body.dtype()) {
    return absl::InvalidArgumentError(absl::StrCat("body forward: ", name, " has dtype ",
                                                   c10::toString(t.scalar_type()),
                                                   ", the body's is ",
                                                   c10::toString(body.dtype())));
  }
  if (t.device() != body.device()) {
    return absl::InvalidArgumentError(absl::StrCat("body forward: ", name, " is on ",
                                                   t.device().str(), ", the body is on ",
                                                   body.device().str()));
  }
  return absl::OkStatus();
}

// A column-major Eigen float matrix [rows, cols] as a CPU float32 tensor [rows, cols]
// (a copy). Column-major memory is the row-major [cols, rows] transpose.
at::Tensor ColumnMajorToTensor(const float* data, int64_t rows, int64_t cols) {
  if (rows * cols == 0) return torch::zeros({rows, cols}, torch::kFloat32);
  return torch::from_blob(const_cast<float*>(data), {cols, rows}, torch::kFloat32)
      .t()
      .contiguous();
}

}  // namespace

absl::StatusOr<at::Tensor> AxisAngleToMatrix(const at::Tensor& axis_angle) {
  if (!axis_angle.defined() || axis_angle.dim() < 1 || axis_angle.size(-1) != 3) {
    return absl::InvalidArgumentError(absl::StrCat(
        "axis-angle to matrix: axis_angle must be [..., 3], got ", SizesString(axis_angle)));
  }
  at::Tensor out;
  SMD_RETURN_IF_ERROR(TorchCall("axis-angle to matrix", [&] { out = Rodrigues(axis_angle); }));
  return out;
}

absl::StatusOr<BodyModelTensors> BodyModelTensors::Create(const BodyModel& model,
                                                          const c10::Device& device,
                                                          c10::ScalarType dtype) {
  SMD_RETURN_IF_ERROR(ValidateBodyModel(model));
  if (!c10::isFloatingType(dtype)) {
    return absl::InvalidArgumentError(absl::StrCat("body tensors: dtype ", c10::toString(dtype),
                                                   " is not floating point"));
  }
  const int64_t n = model.num_vertices(), j = model.num_joints();
  const int64_t s = model.num_shape_components();
  BodyModelTensors body;
  body.num_vertices_ = static_cast<int>(n);
  body.num_shape_components_ = static_cast<int>(s);
  body.parents_ = model.parents;
  SMD_RETURN_IF_ERROR(TorchCall("body tensors", [&] {
    // Everything is assembled on the CPU in float64 (the regressor products below sum
    // thousands of terms) and moved to the device and dtype at the end, copying.
    const auto to_device = [&](const at::Tensor& t) {
      return t.to(device, dtype, /*non_blocking=*/false, /*copy=*/true);
    };
    const at::Tensor v_template =
        torch::from_blob(const_cast<float*>(model.v_template.data()), {n, 3}, torch::kFloat32)
            .to(torch::kFloat64);
    const at::Tensor shapedirs =
        ColumnMajorToTensor(model.shapedirs.data(), 3 * n, s).to(torch::kFloat64).view({n, 3, s});
    const Eigen::MatrixXf dense_regressor = Eigen::MatrixXf(model.j_regressor);
    const at::Tensor regressor =
        ColumnMajorToTensor(dense_regressor.data(), j, n).to(torch::kFloat64);
    body.v_template_ = to_device(v_template);
    body.shapedirs_ = to_device(shapedirs);
    body.j_regressor_ = to_device(regressor);
    body.weights_ = to_device(ColumnMajorToTensor(model.weights.data(), n, j));
    if (model.has_pose_correctives()) {
      body.posedirs_ = to_device(
          ColumnMajorToTensor(model.posedirs.data(), 3 * n, model.posedirs.cols())
              .view({n, 3, model.posedirs.cols()}));
    }
    body.faces_ = torch::from_blob(const_cast<int32_t*>(model.faces.data()),
                                   {model.faces.rows(), 3}, torch::kInt32)
                      .to(device, torch::kInt64, /*non_blocking=*/false, /*copy=*/true);
    body.joint_template_ = to_device(torch::matmul(regressor, v_template));
    body.joint_shapedirs_ =
        to_device(torch::matmul(regressor, shapedirs.view({n, 3 * s})).view({j, 3, s}));
  }));
  return body;
}

absl::StatusOr<BodyForwardOutput> BodyModelTensors::Forward(const at::Tensor& shape,
                                                            const at::Tensor& pose,
                                                            const at::Tensor& translation) const {
  const int64_t n = num_vertices_, j = num_joints(), s = num_shape_components_;
  SMD_RETURN_IF_ERROR(CheckTensor(
      pose, "pose", absl::StrCat("[B, J = ", j, ", 3] (axis-angle)"),
      pose.defined() && pose.dim() == 3 && pose.size(1) == j && pose.size(2) == 3, *this));
  const int64_t b = pose.size(0);
  if (shape.defined()) {
    SMD_RETURN_IF_ERROR(CheckTensor(
        shape, "shape", absl::StrCat("[B = ", b, ", S' <= ", s, "]"),
        shape.dim() == 2 && shape.size(0) == b && shape.size(1) <= s, *this));
  }
  if (translation.defined()) {
    SMD_RETURN_IF_ERROR(CheckTensor(
        translation, "translation", absl::StrCat("[B = ", b, ", 3]"),
        translation.dim() == 2 && translation.size(0) == b && translation.size(1) == 3, *this));
  }

  BodyForwardOutput out;
  SMD_RETURN_IF_ERROR(TorchCall("body forward", [&] {
    // Shape blend and rest joints, [B, N, 3] and [B, J, 3].
    at::Tensor v_shaped = v_template_.unsqueeze(0).expand({b, n, 3});
    at::Tensor rest_joints = joint_template_.unsqueeze(0).expand({b, j, 3});
    const int64_t s_used = shape.defined() ? shape.size(1) : 0;
    if (s_used > 0) {
      const at::Tensor dirs = shapedirs_.view({n * 3, s}).narrow(1, 0, s_used);
      const at::Tensor joint_dirs = joint_shapedirs_.view({j * 3, s}).narrow(1, 0, s_used);
      v_shaped = v_shaped + torch::matmul(shape, dirs.t()).view({b, n, 3});
      rest_joints = rest_joints + torch::matmul(shape, joint_dirs.t()).view({b, j, 3});
    }

    const at::Tensor rotations = Rodrigues(pose);  // [B, J, 3, 3], parent-relative
    const at::Tensor eye = torch::eye(3, pose.options());

    // Pose blend: correctives driven by (R_j - I) of the non-root joints, row-major 3x3.
    at::Tensor v_posed = v_shaped;
    if (posedirs_.defined() && j > 1) {
      const at::Tensor feature = (rotations.narrow(1, 1, j - 1) - eye).reshape({b, 9 * (j - 1)});
      v_posed = v_posed + torch::matmul(feature, posedirs_.view({n * 3, 9 * (j - 1)}).t())
                              .view({b, n, 3});
    }

    // Forward kinematics on rest-relative transforms A_k = G_k [I | -J_k] (G_k: joint k's
    // global transform). A_k = A_parent M_k with M_k = [R_k | J_k - R_k J_k], the rotation
    // R_k about joint k's rest position. At zero pose every M_k, hence every A_k, is the
    // identity exactly, which is what makes rest-pose skinning exact.
    const at::Tensor local_t =
        rest_joints - torch::matmul(rotations, rest_joints.unsqueeze(-1)).squeeze(-1);
    std::vector<at::Tensor> global_r(j), global_t(j);
    for (int64_t k = 0; k < j; ++k) {
      const at::Tensor r_k = rotations.select(1, k);  // [B, 3, 3]
      const at::Tensor t_k = local_t.select(1, k);    // [B, 3]
      const int p = parents_[k];
      if (p < 0) {
        global_r[k] = r_k;
        global_t[k] = t_k;
      } else {
        global_r[k] = torch::matmul(global_r[p], r_k);
        global_t[k] = torch::matmul(global_r[p], t_k.unsqueeze(-1)).squeeze(-1) + global_t[p];
      }
    }
    const at::Tensor a_r = torch::stack(global_r, 1);  // [B, J, 3, 3]
    const at::Tensor a_t = torch::stack(global_t, 1);  // [B, J, 3]
    at::Tensor joints = torch::matmul(a_r, rest_joints.unsqueeze(-1)).squeeze(-1) + a_t;

    // Skinning: blend the deltas A_k - I with the weights, [N, J] x [B, J, 12] -> [B, N, 12].
    const at::Tensor delta = torch::cat({a_r - eye, a_t.unsqueeze(-1)}, -1).reshape({b, j, 12});
    const at::Tensor blended = torch::matmul(weights_, delta).view({b, n, 3, 4});
    at::Tensor vertices =
        v_posed +
        torch::matmul(blended.narrow(-1, 0, 3), v_posed.unsqueeze(-1)).squeeze(-1) +
        blended.select(-1, 3);
    if (translation.defined()) {
      vertices = vertices + translation.unsqueeze(1);
      joints = joints + translation.unsqueeze(1);
    }
    out.vertices = vertices;
    out.joints = joints;
  }));
  return out;
}

absl::StatusOr<Vertices> PoseVertices(const BodyModelTensors& body, const Eigen::VectorXf& shape,
                                      const BodyPose& pose) {
  if (body.dtype() != torch::kFloat32) {
    return absl::InvalidArgumentError("pose vertices: the body tensors must be float32");
  }
  if (pose.rotations.rows() != body.num_joints()) {
    return absl::InvalidArgumentError(absl::StrCat("pose vertices: pose has ",
                                                   pose.rotations.rows(), " joints, the body ",
                                                   body.num_joints()));
  }
  Vertices out;
  absl::Status status = absl::OkStatus();
  SMD_RETURN_IF_ERROR(TorchCall("pose vertices", [&] {
    torch::NoGradGuard no_grad;
    const auto options = torch::TensorOptions().dtype(torch::kFloat32).device(body.device());
    const auto from_cpu = [&](const float* data, std::vector<int64_t> sizes) {
      return torch::from_blob(const_cast<float*>(data), sizes, torch::kFloat32).to(options);
    };
    at::Tensor beta;
    if (shape.size() > 0) beta = from_cpu(shape.data(), {1, shape.size()});
    const at::Tensor rotations = from_cpu(pose.rotations.data(), {1, body.num_joints(), 3});
    const at::Tensor translation = from_cpu(pose.translation.data(), {1, 3});
    absl::StatusOr<BodyForwardOutput> result = body.Forward(beta, rotations, translation);
    if (!result.ok()) {
      status = result.status();
      return;
    }
    const at::Tensor vertices = result->vertices[0].to(torch::kCPU).contiguous();
    out.resize(body.num_vertices(), 3);
    std::memcpy(out.data(), vertices.data_ptr<float>(), sizeof(float) * out.size());
  }));
  SMD_RETURN_IF_ERROR(status);
  return out;
}

}  // namespace smd
