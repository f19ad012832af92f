#include "core/data/internal/clip_resampling.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "core/motion/axis_angle.h"

namespace smd {
namespace data_internal {

MotionClip ResampleClip(const MotionClip& clip, double fps) {
  MotionClip out = clip;
  const int source_frames = clip.num_frames();
  const double duration = (source_frames - 1) / clip.fps;
  // The small epsilon keeps a frame that lands exactly on the last source frame.
  const int frames = static_cast<int>(std::floor(duration * fps + 1e-9)) + 1;
  const int joints = clip.num_joints();
  out.fps = fps;
  out.root_translation.resize(frames, 3);
  out.joint_rotations.resize(frames, 3 * joints);
  for (int f = 0; f < frames; ++f) {
    const double position = std::min<double>(f * clip.fps / fps, source_frames - 1);
    const int a = static_cast<int>(std::floor(position));
    const int b = std::min(a + 1, source_frames - 1);
    const double t = position - a;
    out.root_translation.row(f) =
        clip.root_translation.row(a) * static_cast<float>(1 - t) +
        clip.root_translation.row(b) * static_cast<float>(t);
    for (int j = 0; j < joints; ++j) {
      const Eigen::Quaterniond qa =
          AxisAngleToQuaternion(clip.joint_rotations.block<1, 3>(a, 3 * j).transpose().cast<double>());
      const Eigen::Quaterniond qb =
          AxisAngleToQuaternion(clip.joint_rotations.block<1, 3>(b, 3 * j).transpose().cast<double>());
      out.joint_rotations.block<1, 3>(f, 3 * j) =
          QuaternionToAxisAngle(qa.slerp(t, qb)).cast<float>().transpose();
    }
  }
  return out;
}

}  // namespace data_internal
}  // namespace smd
