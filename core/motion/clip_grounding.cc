#include "core/motion/clip_grounding.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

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

absl::StatusOr<LowestVertexTrack> TrackLowestVertex(const BodyModelTensors& body,
                                                    const MotionClip& clip,
                                                    int batch_frames) {
  SMD_RETURN_IF_ERROR(ValidateMotionClip(clip, body.num_joints()));
  if (body.dtype() != torch::kFloat || !body.device().is_cpu()) {
    return absl::InvalidArgumentError("TrackLowestVertex: body must be float32 on the CPU");
  }
  if (!(clip.fps > 0)) {
    return absl::InvalidArgumentError(absl::StrCat("TrackLowestVertex: clip '", clip.id,
                                                   "' has fps ", clip.fps));
  }
  torch::NoGradGuard no_grad;
  const int frames = clip.num_frames();
  const int joints = clip.num_joints();
  const int64_t n = body.num_vertices();
  const int batch = std::max(1, batch_frames);
  const int shape_size = std::min<int>(static_cast<int>(clip.shape.size()),
                                       body.num_shape_components());
  LowestVertexTrack track;
  track.height.resize(frames);
  track.speed.assign(frames, 0.0f);
  for (int start = 0; start < frames; start += batch) {
    const int count = std::min(batch, frames - start);
    // One frame of halo on each side, for the central difference at the batch's edges.
    const int lo = std::max(0, start - 1);
    const int hi = std::min(frames, start + count + 1);
    const int posed = hi - lo;
    torch::Tensor pose = torch::from_blob(const_cast<float*>(clip.joint_rotations.row(lo).data()),
                                          {posed, joints, 3}, torch::kFloat);
    torch::Tensor translation = torch::from_blob(
        const_cast<float*>(clip.root_translation.row(lo).data()), {posed, 3}, torch::kFloat);
    torch::Tensor shape;
    if (shape_size > 0) {
      shape = torch::from_blob(const_cast<float*>(clip.shape.data()), {1, shape_size},
                               torch::kFloat)
                  .expand({posed, shape_size})
                  .contiguous();
    }
    SMD_ASSIGN_OR_RETURN(BodyForwardOutput out, body.Forward(shape, pose, translation));
    const torch::Tensor vertices = out.vertices.contiguous();  // [posed, N, 3]
    const auto [min_y, argmin] = vertices.select(2, 1).min(/*dim=*/1);
    const torch::Tensor index = argmin.to(torch::kLong).contiguous();
    const float* v = vertices.data_ptr<float>();
    const int64_t* idx = index.data_ptr<int64_t>();
    for (int f = start; f < start + count; ++f) {
      const int i = f - lo;
      const int64_t vertex = idx[i];
      track.height[f] = v[(i * n + vertex) * 3 + 1];
      const int prev = std::max(0, i - 1), next = std::min(posed - 1, i + 1);
      if (prev == next) continue;
      double squared = 0;
      for (int a = 0; a < 3; ++a) {
        const double d = v[(next * n + vertex) * 3 + a] - v[(prev * n + vertex) * 3 + a];
        squared += d * d;
      }
      track.speed[f] = static_cast<float>(std::sqrt(squared) * clip.fps / (next - prev));
    }
  }
  return track;
}

absl::StatusOr<ContactGroundingReport> GroundClipAtContacts(const BodyModelTensors& body,
                                                            const ContactGroundingOptions& options,
                                                            MotionClip* clip) {
  SMD_ASSIGN_OR_RETURN(const LowestVertexTrack track, TrackLowestVertex(body, *clip));
  const int frames = clip->num_frames();
  ContactGroundingReport report;
  report.provisional_shift = Percentile(track.height, options.ground_percentile);
  std::vector<uint8_t> contact(frames, 0);
  for (int f = 0; f < frames; ++f) {
    contact[f] = track.speed[f] < options.max_contact_speed &&
                 track.height[f] - report.provisional_shift < options.max_contact_height;
  }
  // Drop contact runs that are too short to be a foot plant.
  const int min_run =
      std::max(1, static_cast<int>(std::ceil(options.min_contact_seconds * clip->fps - 1e-9)));
  for (int f = 0; f < frames;) {
    if (!contact[f]) {
      ++f;
      continue;
    }
    int end = f;
    while (end < frames && contact[end]) ++end;
    if (end - f < min_run) std::fill(contact.begin() + f, contact.begin() + end, 0);
    f = end;
  }
  std::vector<int> anchors;
  for (int f = 0; f < frames; ++f) {
    if (contact[f]) anchors.push_back(f);
  }
  report.contact_frames = static_cast<int>(anchors.size());
  std::vector<float> shift(frames, report.provisional_shift);
  if (!anchors.empty()) {
    size_t next = 0;  // the first anchor >= f
    for (int f = 0; f < frames; ++f) {
      while (next < anchors.size() && anchors[next] < f) ++next;
      if (next < anchors.size() && anchors[next] == f) {
        shift[f] = track.height[f];
      } else if (next == 0) {
        shift[f] = track.height[anchors.front()];
      } else if (next == anchors.size()) {
        shift[f] = track.height[anchors.back()];
      } else {
        const int a = anchors[next - 1], b = anchors[next];
        const float w = static_cast<float>(f - a) / (b - a);
        shift[f] = (1 - w) * track.height[a] + w * track.height[b];
      }
    }
  }
  const double sigma = options.smoothing_seconds * clip->fps;  // frames
  if (sigma > 0 && frames > 1) {
    const int radius = static_cast<int>(std::ceil(3 * sigma));
    std::vector<double> kernel(radius + 1);
    for (int k = 0; k <= radius; ++k) kernel[k] = std::exp(-0.5 * k * k / (sigma * sigma));
    std::vector<float> smoothed(frames);
    for (int f = 0; f < frames; ++f) {
      // Renormalised where the window runs past the clip's ends.
      double sum = 0, weight = 0;
      for (int g = std::max(0, f - radius); g <= std::min(frames - 1, f + radius); ++g) {
        sum += kernel[std::abs(g - f)] * shift[g];
        weight += kernel[std::abs(g - f)];
      }
      smoothed[f] = static_cast<float>(sum / weight);
    }
    shift.swap(smoothed);
  }
  double sum = 0;
  for (int f = 0; f < frames; ++f) {
    // Never below the ground: the shift may lift a frame, not sink it.
    shift[f] = std::min(shift[f], track.height[f]);
    clip->root_translation(f, 1) -= shift[f];
    sum += shift[f];
    if (f > 0) report.max_step = std::max(report.max_step, std::abs(shift[f] - shift[f - 1]));
  }
  report.mean_shift = static_cast<float>(sum / frames);
  return report;
}

absl::StatusOr<float> GroundClip(const BodyModelTensors& body, double percentile,
                                 MotionClip* clip) {
  SMD_ASSIGN_OR_RETURN(std::vector<float> lowest, LowestVertexPerFrame(body, *clip));
  const float shift = Percentile(std::move(lowest), percentile);
  clip->root_translation.col(1).array() -= shift;
  return shift;
}

}  // namespace smd
