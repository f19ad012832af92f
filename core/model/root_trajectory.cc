#include "core/model/root_trajectory.h"

#include <Eigen/Geometry>

#include "core/body/body_forward.h"
#include "core/motion/axis_angle.h"

namespace smd {
namespace {

// Rotates the ground-plane components of `v` [..., 3] by `theta` [...] about +Y (the
// rotation taking +Z to (sin θ, 0, cos θ)); y passes through.
torch::Tensor RotateAboutY(const torch::Tensor& v, const torch::Tensor& theta) {
  torch::Tensor c = theta.cos(), s = theta.sin();
  torch::Tensor x = v.select(-1, 0), y = v.select(-1, 1), z = v.select(-1, 2);
  return torch::stack({c * x + s * z, y, -s * x + c * z}, -1);
}

}  // namespace

torch::Tensor HeadingAngle(const torch::Tensor& axis_angle) {
  // The shape is [..., 3] by the callers' contract, so the status is always OK.
  torch::Tensor forward = AxisAngleToMatrix(axis_angle)->select(-1, 2);  // R e_z
  return torch::atan2(forward.select(-1, 0), forward.select(-1, 2));
}

torch::Tensor ToRootVelocity(const torch::Tensor& rows) {
  const int64_t root = rows.size(-2) - 2;
  torch::Tensor theta = HeadingAngle(rows.select(-2, root));  // [..., F]
  torch::Tensor p = rows.select(-2, root + 1);                // [..., F, 3]
  torch::Tensor previous = torch::cat({torch::zeros_like(p.narrow(-2, 0, 1)), p.narrow(-2, 0, p.size(-2) - 1)}, -2);
  torch::Tensor local = RotateAboutY(p - previous, -theta);
  torch::Tensor velocity = torch::stack({local.select(-1, 0), p.select(-1, 1), local.select(-1, 2)}, -1);
  return torch::cat({rows.narrow(-2, 0, root + 1), velocity.unsqueeze(-2)}, -2);
}

torch::Tensor FaceForward(const torch::Tensor& rows) {
  const int64_t root = rows.size(-2) - 2;
  torch::Tensor out = rows.contiguous().clone();
  const float theta0 = HeadingAngle(out[0][root]).item<float>();
  const Eigen::Quaterniond turn(Eigen::AngleAxisd(-theta0, Eigen::Vector3d::UnitY()));
  torch::Tensor rotation = out.select(-2, root);  // [F, 3] view
  auto r = rotation.accessor<float, 2>();
  for (int64_t f = 0; f < out.size(0); ++f) {
    const Eigen::Vector3d v = QuaternionToAxisAngle(
        turn * AxisAngleToQuaternion(Eigen::Vector3d(r[f][0], r[f][1], r[f][2])));
    for (int a = 0; a < 3; ++a) r[f][a] = static_cast<float>(v[a]);
  }
  out.select(-2, root + 1).copy_(RotateAboutY(out.select(-2, root + 1), torch::full({out.size(0)}, -theta0)));
  return out;
}

torch::Tensor FromRootVelocity(const torch::Tensor& rows) {
  return FromRootVelocityAlong(rows, HeadingAngle(rows.select(-2, rows.size(-2) - 2)));
}

torch::Tensor FromRootVelocityAlong(const torch::Tensor& rows, const torch::Tensor& theta) {
  const int64_t root = rows.size(-2) - 2;
  torch::Tensor v = rows.select(-2, root + 1);
  torch::Tensor world = RotateAboutY(v, theta).cumsum(-2);  // [..., F, 3]; y is overwritten
  torch::Tensor p = torch::stack({world.select(-1, 0), v.select(-1, 1), world.select(-1, 2)}, -1);
  return torch::cat({rows.narrow(-2, 0, root + 1), p.unsqueeze(-2)}, -2);
}

}  // namespace smd
