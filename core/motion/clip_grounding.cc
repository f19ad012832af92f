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

namespace {

// The lowest vertex of frames [begin, end) of `v` ([frames, n, 3] row-major) and that
// vertex's horizontal speed, by central difference over the neighbouring frames within
// [0, frames) (one-sided at the ends). Writes height[f - begin] and speed[f - begin].
void TrackSpan(const float* v, int frames, int64_t n, int begin, int end, double fps,
               float* height, float* speed, int* lowest) {
  for (int i = begin; i < end; ++i) {
    const float* frame = v + i * n * 3;
    int64_t vertex = 0;
    for (int64_t j = 1; j < n; ++j) {
      if (frame[j * 3 + 1] < frame[vertex * 3 + 1]) vertex = j;
    }
    height[i - begin] = frame[vertex * 3 + 1];
    lowest[i - begin] = static_cast<int>(vertex);
    speed[i - begin] = 0.0f;
    const int prev = std::max(0, i - 1), next = std::min(frames - 1, i + 1);
    if (prev == next) continue;
    double squared = 0;
    for (int a : {0, 2}) {
      const double d = v[(next * n + vertex) * 3 + a] - v[(prev * n + vertex) * 3 + a];
      squared += d * d;
    }
    speed[i - begin] = static_cast<float>(std::sqrt(squared) * fps / (next - prev));
  }
}

}  // namespace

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
  const int batch = std::max(1, batch_frames);
  const int shape_size = std::min<int>(static_cast<int>(clip.shape.size()),
                                       body.num_shape_components());
  LowestVertexTrack track;
  track.height.resize(frames);
  track.speed.assign(frames, 0.0f);
  track.vertex.assign(frames, 0);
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
    TrackSpan(vertices.data_ptr<float>(), posed, body.num_vertices(), start - lo,
              start - lo + count, clip.fps, &track.height[start], &track.speed[start],
              &track.vertex[start]);
  }
  return track;
}

absl::StatusOr<LowestVertexTrack> TrackLowestVertex(const MeshMotion& motion) {
  if (!(motion.fps > 0) || motion.num_frames() < 1 || motion.num_vertices() < 1) {
    return absl::InvalidArgumentError(absl::StrCat("TrackLowestVertex: motion has ",
                                                   motion.num_frames(), " frames of ",
                                                   motion.num_vertices(), " vertices at fps ",
                                                   motion.fps));
  }
  LowestVertexTrack track;
  track.height.resize(motion.num_frames());
  track.speed.resize(motion.num_frames());
  track.vertex.resize(motion.num_frames());
  TrackSpan(motion.vertices.data(), motion.num_frames(), motion.num_vertices(), 0,
            motion.num_frames(), motion.fps, track.height.data(), track.speed.data(),
            track.vertex.data());
  return track;
}

std::vector<float> ContactGroundShift(const LowestVertexTrack& track, double fps,
                                      const ContactGroundingOptions& options,
                                      ContactGroundingReport* report) {
  const int frames = static_cast<int>(track.height.size());
  *report = ContactGroundingReport();
  report->provisional_shift = Percentile(track.height, options.ground_percentile);
  std::vector<uint8_t> contact(frames, 0);
  for (int f = 0; f < frames; ++f) {
    contact[f] = track.speed[f] < options.max_contact_speed &&
                 track.height[f] - report->provisional_shift < options.max_contact_height;
  }
  // Drop contact runs that are too short to be a foot plant.
  const int min_run =
      std::max(1, static_cast<int>(std::ceil(options.min_contact_seconds * fps - 1e-9)));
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
  report->contact_frames = static_cast<int>(anchors.size());
  std::vector<float> shift(frames, report->provisional_shift);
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
  const double sigma = options.smoothing_seconds * fps;  // frames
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
    if (options.lift_below_ground) shift[f] = std::min(shift[f], track.height[f]);
    sum += shift[f];
    if (f > 0) report->max_step = std::max(report->max_step, std::abs(shift[f] - shift[f - 1]));
  }
  report->mean_shift = frames > 0 ? static_cast<float>(sum / frames) : 0.0f;
  return shift;
}

absl::StatusOr<ContactGroundingReport> GroundClipAtContacts(const BodyModelTensors& body,
                                                            const ContactGroundingOptions& options,
                                                            MotionClip* clip) {
  SMD_ASSIGN_OR_RETURN(const LowestVertexTrack track, TrackLowestVertex(body, *clip));
  ContactGroundingReport report;
  const std::vector<float> shift = ContactGroundShift(track, clip->fps, options, &report);
  for (int f = 0; f < clip->num_frames(); ++f) clip->root_translation(f, 1) -= shift[f];
  return report;
}

absl::StatusOr<ContactGroundingReport> GroundMeshMotion(const ContactGroundingOptions& options,
                                                        MeshMotion* motion) {
  SMD_ASSIGN_OR_RETURN(const LowestVertexTrack track, TrackLowestVertex(*motion));
  ContactGroundingReport report;
  const std::vector<float> shift = ContactGroundShift(track, motion->fps, options, &report);
  std::vector<Eigen::Vector3f> offsets;
  for (float down : shift) offsets.emplace_back(0.0f, -down, 0.0f);
  ShiftFrames(offsets, motion);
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
