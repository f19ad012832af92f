#include "core/motion/clip_grounding.h"

#include <algorithm>
#include <cmath>

#include <torch/torch.h>

#include "absl/strings/str_cat.h"
#include "core/util/status_macros.h"

namespace smd {

absl::StatusOr<std::vector<float>> LowestVertexPerFrame(const BodyModelTensors& body,
                                                        const MotionClip& clip,
                                                        int batch_frames) {
  SMD_RETURN_IF_ERROR(ValidateMotionClip(clip, body.num_joints()));
  if (body.dtype() != torch::kFloat || !body.device().is_cpu()) {
    return absl::InvalidArgumentError("LowestVertexPerFrame: body must be float32 on the CPU");
  }
  torch::NoGradGuard no_grad;
  const int frames = clip.num_frames();
  const int joints = clip.num_joints();
  const int batch = std::max(1, batch_frames);
  std::vector<float> lowest(frames);
  const int shape_size = std::min<int>(static_cast<int>(clip.shape.size()),
                                       body.num_shape_components());
  for (int start = 0; start < frames; start += batch) {
    const int count = std::min(batch, frames - start);
    // The clip's arrays are row-major, so a block of frames is contiguous.
    torch::Tensor pose = torch::from_blob(const_cast<float*>(clip.joint_rotations.row(start).data()),
                                          {count, joints, 3}, torch::kFloat);
    torch::Tensor translation = torch::from_blob(
        const_cast<float*>(clip.root_translation.row(start).data()), {count, 3}, torch::kFloat);
    torch::Tensor shape;
    if (shape_size > 0) {
      shape = torch::from_blob(const_cast<float*>(clip.shape.data()), {1, shape_size},
                               torch::kFloat)
                  .expand({count, shape_size})
                  .contiguous();
    }
    SMD_ASSIGN_OR_RETURN(BodyForwardOutput out, body.Forward(shape, pose, translation));
    torch::Tensor min_y = std::get<0>(out.vertices.select(2, 1).min(/*dim=*/1)).contiguous();
    const float* data = min_y.data_ptr<float>();
    std::copy(data, data + count, lowest.begin() + start);
  }
  return lowest;
}

float Percentile(std::vector<float> values, double percentile) {
  std::sort(values.begin(), values.end());
  const double position = std::clamp(percentile, 0.0, 1.0) * (values.size() - 1);
  const size_t below = static_cast<size_t>(std::floor(position));
  const size_t above = std::min(below + 1, values.size() - 1);
  const double t = position - below;
  return static_cast<float>(values[below] * (1 - t) + values[above] * t);
}

absl::StatusOr<float> GroundClip(const BodyModelTensors& body, double percentile,
                                 MotionClip* clip) {
  SMD_ASSIGN_OR_RETURN(std::vector<float> lowest, LowestVertexPerFrame(body, *clip));
  const float shift = Percentile(std::move(lowest), percentile);
  clip->root_translation.col(1).array() -= shift;
  return shift;
}

}  // namespace smd
