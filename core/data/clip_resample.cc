#include "core/data/clip_resample.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "absl/strings/str_cat.h"
#include "core/util/status_macros.h"

namespace smd {
namespace {

Eigen::Quaterniond ToQuaternion(const float* r) {
  const Eigen::Vector3d v(r[0], r[1], r[2]);
  const double angle = v.norm();
  if (angle < 1e-12) return Eigen::Quaterniond::Identity();
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, v / angle));
}

void FromQuaternion(const Eigen::Quaterniond& q, float* out) {
  const Eigen::AngleAxisd aa(q.normalized());
  Eigen::Vector3d v = aa.axis() * aa.angle();
  // AngleAxis gives angles in [0, pi]; an identity rotation has an arbitrary axis.
  if (!std::isfinite(v.x()) || aa.angle() < 1e-12) v.setZero();
  for (int i = 0; i < 3; ++i) out[i] = static_cast<float>(v(i));
}

}  // namespace

absl::StatusOr<MotionClip> ResampleClip(const MotionClip& clip, double fps) {
  if (!(fps > 0)) return absl::InvalidArgumentError(absl::StrCat("resample: fps ", fps));
  SMD_RETURN_IF_ERROR(ValidateMotionClip(clip, clip.num_joints()));
  if (std::abs(clip.fps - fps) < 1e-9) return clip;
  const int frames = clip.num_frames();
  const int joints = clip.num_joints();
  const double duration = (frames - 1) / clip.fps;
  // A small tolerance so that exact multiples (e.g. 120 -> 20 fps) keep their last frame.
  const int out_frames = static_cast<int>(std::floor(duration * fps + 1e-6)) + 1;
  MotionClip out = clip;
  out.fps = fps;
  out.root_translation.resize(out_frames, 3);
  out.joint_rotations.resize(out_frames, 3 * joints);
  for (int i = 0; i < out_frames; ++i) {
    const double t = std::min(i / fps * clip.fps, static_cast<double>(frames - 1));
    const int a = std::min(static_cast<int>(std::floor(t)), frames - 1);
    const int b = std::min(a + 1, frames - 1);
    const double w = t - a;
    out.root_translation.row(i) =
        ((1 - w) * clip.root_translation.row(a).cast<double>() +
         w * clip.root_translation.row(b).cast<double>())
            .cast<float>();
    for (int j = 0; j < joints; ++j) {
      const Eigen::Quaterniond qa = ToQuaternion(&clip.joint_rotations(a, 3 * j));
      const Eigen::Quaterniond qb = ToQuaternion(&clip.joint_rotations(b, 3 * j));
      FromQuaternion(qa.slerp(w, qb), &out.joint_rotations(i, 3 * j));
    }
  }
  return out;
}

}  // namespace smd
