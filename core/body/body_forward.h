// The body forward pass with SMPL semantics, in LibTorch: (shape, pose, translation) ->
// posed vertices and joints, batched, on the body's device, differentiable through
// autograd with respect to every input.
//
//   SMD_ASSIGN_OR_RETURN(BodyModelTensors body,
//                        BodyModelTensors::Create(model, torch::kCUDA));
//   SMD_ASSIGN_OR_RETURN(BodyForwardOutput out, body.Forward(betas, pose, translation));
//   out.vertices;  // [B, N, 3]
//
// The steps: shape blend v_shaped = T + shapedirs . beta; rest joints J = regressor .
// v_shaped; pose blend v_posed = v_shaped + posedirs . vec(R_j - I, j = 1..J-1) when the
// model has pose correctives; forward kinematics along `parents`; linear blend skinning of
// v_posed with the rest-relative joint transforms; plus the translation.
//
// Only ATen's Tensor header is included here, not <torch/torch.h>, so that including this
// header stays cheap.
#ifndef SMD_CORE_BODY_BODY_FORWARD_H_
#define SMD_CORE_BODY_BODY_FORWARD_H_

#include <vector>

#include <ATen/core/Tensor.h>
#include <c10/core/Device.h>
#include <c10/core/ScalarType.h>

#include "absl/status/statusor.h"
#include "core/body/body_model.h"
#include "core/body/poses.h"
#include "core/geometry/mesh.h"

namespace smd {

struct BodyForwardOutput {
  at::Tensor vertices;  // [B, N, 3] posed vertices, metres, the body's dtype and device
  at::Tensor joints;    // [B, J, 3] posed joint positions (the kinematic chain's origins)
};

// A BodyModel's arrays as tensors on one device, in one floating dtype, plus the forward
// pass. Constant after construction; Forward is const and thread-safe. Cheap to copy
// (tensors are shared, never modified).
class BodyModelTensors {
 public:
  // Copies `model`'s arrays to `device` as `dtype` (kFloat or kDouble; double is for
  // gradient checks). INVALID_ARGUMENT if the model fails ValidateBodyModel or `dtype` is
  // not floating point; INTERNAL/INVALID_ARGUMENT if LibTorch cannot place the tensors
  // (e.g. a CUDA device in a CPU-only build).
  static absl::StatusOr<BodyModelTensors> Create(const BodyModel& model,
                                                 const c10::Device& device,
                                                 c10::ScalarType dtype = c10::kFloat);

  // shape: [B, S'] with S' <= S (the first S' components are used; the rest are 0), or
  //        undefined for the mean shape.
  // pose: [B, J, 3] axis-angle per joint, radians, in the parent's frame (joint 0: the
  //       root's global orientation).
  // translation: [B, 3] metres added to every vertex and joint, or undefined for none.
  // REQUIRES: defined tensors have the body's dtype and device. Otherwise
  // INVALID_ARGUMENT naming the argument and its expected shape, dtype or device.
  //
  // With zero shape and zero pose the output vertices equal the template exactly, and with
  // zero pose they equal the shaped template exactly (the skinning below blends
  // A_j - I, which is LBS for weight rows summing to 1 and exactly 0 at rest).
  absl::StatusOr<BodyForwardOutput> Forward(const at::Tensor& shape, const at::Tensor& pose,
                                            const at::Tensor& translation) const;

  int num_vertices() const { return num_vertices_; }
  int num_joints() const { return static_cast<int>(parents_.size()); }
  int num_shape_components() const { return num_shape_components_; }
  bool has_pose_correctives() const { return posedirs_.defined(); }
  const std::vector<int>& parents() const { return parents_; }
  c10::Device device() const { return v_template_.device(); }
  c10::ScalarType dtype() const { return v_template_.scalar_type(); }

  const at::Tensor& v_template() const { return v_template_; }    // [N, 3]
  const at::Tensor& faces() const { return faces_; }              // [M, 3] int64
  const at::Tensor& shapedirs() const { return shapedirs_; }      // [N, 3, S]
  const at::Tensor& posedirs() const { return posedirs_; }        // [N, 3, 9 (J - 1)] or undefined
  const at::Tensor& j_regressor() const { return j_regressor_; }  // [J, N] dense
  const at::Tensor& weights() const { return weights_; }          // [N, J]

 private:
  BodyModelTensors() = default;

  int num_vertices_ = 0;
  int num_shape_components_ = 0;
  std::vector<int> parents_;
  at::Tensor v_template_;
  at::Tensor faces_;
  at::Tensor shapedirs_;
  at::Tensor posedirs_;
  at::Tensor j_regressor_;
  at::Tensor weights_;
  // The regressor applied ahead of time: J(beta) = joint_template_ + joint_shapedirs_ .
  // beta, equal to regressor . v_shaped but without a [J, N] x [B, N, 3] product per call.
  at::Tensor joint_template_;   // [J, 3]
  at::Tensor joint_shapedirs_;  // [J, 3, S]
};

// One body on the CPU side, Eigen in and out (tools and tests): the posed vertices [N, 3]
// for `shape` ([S'] with S' <= S; empty for the mean shape) and `pose` ([J, 3] plus a
// translation). Runs under NoGradGuard. INVALID_ARGUMENT as Forward, or if `body` is not
// float32.
absl::StatusOr<Vertices> PoseVertices(const BodyModelTensors& body, const Eigen::VectorXf& shape,
                                      const BodyPose& pose);

// Rotation matrices of axis-angle vectors (Rodrigues' formula), finite and differentiable
// everywhere including the zero vector, where it switches to a Taylor expansion.
// axis_angle: [..., 3] floating -> [..., 3, 3], same dtype and device. INVALID_ARGUMENT if
// the last dimension is not 3.
absl::StatusOr<at::Tensor> AxisAngleToMatrix(const at::Tensor& axis_angle);

}  // namespace smd

#endif  // SMD_CORE_BODY_BODY_FORWARD_H_
