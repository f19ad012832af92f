#include "core/motion/internal/clip_posing.h"

#include <cstring>

#include <torch/torch.h>

#include "absl/strings/str_cat.h"
#include "core/util/status_macros.h"
#include "core/util/torch_status.h"

namespace smd {
namespace motion_internal {
namespace {

// Runs the forward pass over all frames; `fn` receives the [F, N, 3] CPU float tensor.
absl::Status ForwardClip(const BodyModelTensors& body, const MotionClip& clip,
                         const std::function<void(const at::Tensor&)>& fn) {
  if (body.dtype() != torch::kFloat32) {
    return absl::InvalidArgumentError("pose clip: the body tensors must be float32");
  }
  if (clip.num_joints() != body.num_joints() || clip.num_frames() < 1 ||
      static_cast<int>(clip.shape.size()) > body.num_shape_components()) {
    return absl::InvalidArgumentError(absl::StrCat(
        "pose clip '", clip.id, "': ", clip.num_frames(), " frames of ", clip.num_joints(),
        " joints and ", clip.shape.size(), " shape coefficients do not fit a body of ",
        body.num_joints(), " joints and ", body.num_shape_components(), " components"));
  }
  absl::Status status = absl::OkStatus();
  SMD_RETURN_IF_ERROR(TorchCall("pose clip", [&] {
    torch::NoGradGuard no_grad;
    const int64_t frames = clip.num_frames();
    const auto options = torch::TensorOptions().dtype(torch::kFloat32).device(body.device());
    at::Tensor beta;
    if (!clip.shape.empty()) {
      beta = torch::from_blob(const_cast<float*>(clip.shape.data()),
                              {1, static_cast<int64_t>(clip.shape.size())}, torch::kFloat32)
                 .to(options)
                 .expand({frames, static_cast<int64_t>(clip.shape.size())})
                 .contiguous();
    }
    const at::Tensor pose =
        torch::from_blob(const_cast<float*>(clip.joint_rotations.data()),
                         {frames, clip.num_joints(), 3}, torch::kFloat32)
            .to(options);
    const at::Tensor translation =
        torch::from_blob(const_cast<float*>(clip.root_translation.data()), {frames, 3},
                         torch::kFloat32)
            .to(options);
    absl::StatusOr<BodyForwardOutput> out = body.Forward(beta, pose, translation);
    if (!out.ok()) {
      status = out.status();
      return;
    }
    fn(out->vertices.to(torch::kCPU).contiguous());
  }));
  return status;
}

}  // namespace

absl::StatusOr<RowMatrixXf> PoseClipVertices(const BodyModelTensors& body,
                                             const MotionClip& clip) {
  RowMatrixXf out;
  SMD_RETURN_IF_ERROR(ForwardClip(body, clip, [&](const at::Tensor& v) {
    out.resize(clip.num_frames(), 3 * body.num_vertices());
    std::memcpy(out.data(), v.data_ptr<float>(), sizeof(float) * out.size());
  }));
  return out;
}

absl::StatusOr<std::vector<float>> LowestVertexHeights(const BodyModelTensors& body,
                                                       const MotionClip& clip) {
  std::vector<float> out;
  SMD_RETURN_IF_ERROR(ForwardClip(body, clip, [&](const at::Tensor& v) {
    const at::Tensor lowest = std::get<0>(v.select(2, 1).min(1)).contiguous();  // [F]
    out.assign(lowest.data_ptr<float>(), lowest.data_ptr<float>() + lowest.numel());
  }));
  return out;
}

absl::Status GroundClip(const BodyModelTensors& body, const std::vector<uint8_t>& grounded,
                        MotionClip* clip) {
  const int frames = clip->num_frames();
  if (static_cast<int>(grounded.size()) != frames) {
    return absl::InvalidArgumentError(absl::StrCat("ground clip: ", grounded.size(),
                                                   " contact flags for ", frames, " frames"));
  }
  SMD_ASSIGN_OR_RETURN(const std::vector<float> lowest, LowestVertexHeights(body, *clip));
  std::vector<int> anchors;
  for (int f = 0; f < frames; ++f) {
    if (grounded[f]) anchors.push_back(f);
  }
  if (anchors.empty()) return absl::OkStatus();
  size_t next = 0;  // first anchor >= f
  for (int f = 0; f < frames; ++f) {
    while (next < anchors.size() && anchors[next] < f) ++next;
    float shift;
    if (next < anchors.size() && anchors[next] == f) {
      shift = -lowest[f];
    } else if (next == 0) {
      shift = -lowest[anchors.front()];
    } else if (next == anchors.size()) {
      shift = -lowest[anchors.back()];
    } else {
      const int a = anchors[next - 1], b = anchors[next];
      const float w = static_cast<float>(f - a) / (b - a);
      shift = -((1 - w) * lowest[a] + w * lowest[b]);
    }
    clip->root_translation(f, 1) += shift;
  }
  return absl::OkStatus();
}

}  // namespace motion_internal
}  // namespace smd
