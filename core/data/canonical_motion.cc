#include "core/data/canonical_motion.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <Eigen/Geometry>
#include <torch/torch.h>

#include "absl/strings/str_cat.h"
#include "core/util/status_macros.h"
#include "core/util/torch_status.h"

namespace smd {
namespace {

// Frames posed per forward call: bounds the [B, N, 16] skinning intermediate (about
// 110 MB at B = 256, N = 7,000) whatever the clip length.
constexpr int kPoseChunkFrames = 256;

absl::Status CheckRootArrays(const RowMatrixXf& position, const RowMatrixXf& rotation,
                             Eigen::Index frames, absl::string_view context) {
  if (position.rows() != frames || position.cols() != 3 || rotation.rows() != frames ||
      rotation.cols() != 3) {
    return absl::InvalidArgumentError(absl::StrCat(
        context, ": root arrays must be [F, 3] with F = ", frames, ", got position [",
        position.rows(), ", ", position.cols(), "] and rotation [", rotation.rows(), ", ",
        rotation.cols(), "]"));
  }
  return absl::OkStatus();
}

}  // namespace

Eigen::Matrix3f AxisAngleMatrix(const Eigen::Vector3f& axis_angle) {
  // Double inside so that float32 round trips (R^T R = I) stay at float precision.
  const Eigen::Vector3d r = axis_angle.cast<double>();
  const double angle = r.norm();
  if (angle < 1e-12) return Eigen::Matrix3f::Identity();
  return Eigen::AngleAxisd(angle, r / angle).toRotationMatrix().cast<float>();
}

absl::StatusOr<PosedClip> PoseClip(const BodyModelTensors& body, const MotionClip& clip) {
  SMD_RETURN_IF_ERROR(ValidateMotionClip(clip, body.num_joints()));
  if (body.dtype() != torch::kFloat32) {
    return absl::InvalidArgumentError("pose clip: the body tensors must be float32");
  }
  const int s = static_cast<int>(clip.shape.size());
  if (s > body.num_shape_components()) {
    return absl::InvalidArgumentError(absl::StrCat("pose clip ", clip.id, ": shape has ", s,
                                                   " components, the body ",
                                                   body.num_shape_components()));
  }
  const int frames = clip.num_frames();
  const int n = body.num_vertices();
  const int j = body.num_joints();
  PosedClip posed;
  posed.vertices.resize(frames, Eigen::Index{n} * 3);
  posed.root_position.resize(frames, 3);
  posed.root_rotation = clip.joint_rotations.leftCols(3);
  absl::Status status = absl::OkStatus();
  SMD_RETURN_IF_ERROR(TorchCall(absl::StrCat("pose clip ", clip.id), [&] {
    torch::NoGradGuard no_grad;
    const auto options = torch::TensorOptions().dtype(torch::kFloat32).device(body.device());
    const auto to_body = [&](const float* data, std::vector<int64_t> sizes) {
      return torch::from_blob(const_cast<float*>(data), sizes, torch::kFloat32).to(options);
    };
    for (int first = 0; first < frames && status.ok(); first += kPoseChunkFrames) {
      const int count = std::min(kPoseChunkFrames, frames - first);
      at::Tensor beta;
      if (s > 0) beta = to_body(clip.shape.data(), {1, s}).expand({count, s}).contiguous();
      const at::Tensor pose = to_body(clip.joint_rotations.row(first).data(), {count, j, 3});
      const at::Tensor trans = to_body(clip.root_translation.row(first).data(), {count, 3});
      absl::StatusOr<BodyForwardOutput> out = body.Forward(beta, pose, trans);
      if (!out.ok()) {
        status = out.status();
        return;
      }
      const at::Tensor v = out->vertices.to(torch::kCPU).contiguous();
      const at::Tensor root = out->joints.select(1, 0).to(torch::kCPU).contiguous();
      std::memcpy(posed.vertices.row(first).data(), v.data_ptr<float>(),
                  sizeof(float) * size_t{static_cast<size_t>(count)} * n * 3);
      std::memcpy(posed.root_position.row(first).data(), root.data_ptr<float>(),
                  sizeof(float) * size_t{static_cast<size_t>(count)} * 3);
    }
  }));
  SMD_RETURN_IF_ERROR(status);
  return posed;
}

absl::StatusOr<CanonicalFrames> CanonicaliseFrames(const PosedClip& posed) {
  const Eigen::Index frames = posed.vertices.rows();
  SMD_RETURN_IF_ERROR(
      CheckRootArrays(posed.root_position, posed.root_rotation, frames, "canonicalise"));
  if (posed.vertices.cols() % 3 != 0) {
    return absl::InvalidArgumentError("canonicalise: vertex frames must be [F, N * 3]");
  }
  const Eigen::Index n = posed.vertices.cols() / 3;
  CanonicalFrames out;
  out.vertices.resize(frames, n * 3);
  out.root_position = posed.root_position;
  out.root_rotation = posed.root_rotation;
  for (Eigen::Index f = 0; f < frames; ++f) {
    const Eigen::Matrix3f r = AxisAngleMatrix(posed.root_rotation.row(f).transpose());
    const Eigen::RowVector3f p = posed.root_position.row(f);
    Eigen::Map<const Vertices> v(posed.vertices.row(f).data(), n, 3);
    Eigen::Map<Vertices> c(out.vertices.row(f).data(), n, 3);
    // Row vectors: (R^T (v - p))^T = (v - p)^T R.
    c.noalias() = (v.rowwise() - p) * r;
  }
  return out;
}

absl::StatusOr<FrameBatch> RestoreFrames(const FrameBatch& canonical_vertices,
                                         const RowMatrixXf& root_position,
                                         const RowMatrixXf& root_rotation) {
  const Eigen::Index frames = canonical_vertices.rows();
  SMD_RETURN_IF_ERROR(CheckRootArrays(root_position, root_rotation, frames, "restore"));
  if (canonical_vertices.cols() % 3 != 0) {
    return absl::InvalidArgumentError("restore: vertex frames must be [F, N * 3]");
  }
  const Eigen::Index n = canonical_vertices.cols() / 3;
  FrameBatch world(frames, n * 3);
  for (Eigen::Index f = 0; f < frames; ++f) {
    const Eigen::Matrix3f r = AxisAngleMatrix(root_rotation.row(f).transpose());
    const Eigen::RowVector3f p = root_position.row(f);
    Eigen::Map<const Vertices> c(canonical_vertices.row(f).data(), n, 3);
    Eigen::Map<Vertices> v(world.row(f).data(), n, 3);
    v.noalias() = c * r.transpose();
    v.rowwise() += p;
  }
  return world;
}

absl::StatusOr<MotionSample> EncodeMotionSample(const SpectralBasis& basis,
                                                const CanonicalFrames& frames, int first,
                                                int count) {
  if (first < 0 || count <= 0 || first + count > frames.num_frames()) {
    return absl::InvalidArgumentError(absl::StrCat("encode sample: frames [", first, ", ",
                                                   first + count, ") outside [0, ",
                                                   frames.num_frames(), ")"));
  }
  if (frames.vertices.cols() != Eigen::Index{basis.num_vertices} * 3) {
    return absl::InvalidArgumentError(absl::StrCat("encode sample: frames have ",
                                                   frames.vertices.cols() / 3,
                                                   " vertices, the basis ", basis.num_vertices));
  }
  const int k = basis.k();
  SMD_ASSIGN_OR_RETURN(FrameBatch coefficients,
                       SpectralForwardFrames(basis, frames.vertices.middleRows(first, count)));
  MotionSample sample;
  sample.ground_origin = Eigen::Vector3f(frames.root_position(first, 0), 0.0f,
                                         frames.root_position(first, 2));
  sample.rows.resize(count, Eigen::Index{k + 2} * 3);
  sample.rows.leftCols(Eigen::Index{k} * 3) = coefficients;
  for (int f = 0; f < count; ++f) {
    sample.rows.block<1, 3>(f, Eigen::Index{k} * 3) = frames.root_rotation.row(first + f);
    sample.rows.block<1, 3>(f, Eigen::Index{k + 1} * 3) =
        frames.root_position.row(first + f) - sample.ground_origin.transpose();
  }
  return sample;
}

absl::StatusOr<FrameBatch> RestoreWorldMesh(const SpectralBasis& basis, const FrameBatch& rows,
                                            const Eigen::Vector3f& ground_origin) {
  if (rows.cols() % 3 != 0 || rows.cols() / 3 < 3 || rows.cols() / 3 - 2 > basis.k()) {
    return absl::InvalidArgumentError(absl::StrCat(
        "restore world mesh: sample rows have ", rows.cols(),
        " values per frame, expected (k' + 2) * 3 with 1 <= k' <= ", basis.k()));
  }
  const Eigen::Index k = rows.cols() / 3 - 2;
  SMD_ASSIGN_OR_RETURN(FrameBatch canonical, SpectralInverseFrames(basis, rows.leftCols(k * 3)));
  RowMatrixXf rotation = rows.middleCols(k * 3, 3);
  RowMatrixXf position = rows.middleCols((k + 1) * 3, 3);
  position.rowwise() += ground_origin.transpose();
  return RestoreFrames(canonical, position, rotation);
}

}  // namespace smd
