#include "core/data/amass.h"

#include <cmath>
#include <filesystem>
#include <vector>

#include <Eigen/Geometry>

#include "absl/strings/str_cat.h"
#include "core/data/internal/clip_resampling.h"
#include "core/util/status_macros.h"

namespace smd {
namespace {

// The body joints SMPL, SMPL-H and SMPL-X share, in the same order.
constexpr int kSharedBodyJoints = 22;

absl::StatusOr<const NpyArray*> Find(const NpzArrays& arrays, absl::string_view source,
                                     const std::string& name) {
  auto it = arrays.find(name);
  if (it == arrays.end()) {
    return absl::InvalidArgumentError(absl::StrCat(source, ": missing array '", name, "'"));
  }
  if (it->second.dtype == NpyDtype::kBool) {
    return absl::InvalidArgumentError(absl::StrCat(source, ": array '", name, "' is boolean"));
  }
  return &it->second;
}

absl::Status CheckFinite(const std::vector<double>& values, absl::string_view source,
                         absl::string_view name) {
  for (size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) {
      return absl::InvalidArgumentError(
          absl::StrCat(source, ": array '", name, "' has a non-finite value at element ", i));
    }
  }
  return absl::OkStatus();
}

// The shaped rest position of joint 0 for the first shape.size() coefficients.
Eigen::Vector3d RestRoot(const BodyModel& body, const std::vector<float>& shape) {
  Eigen::Vector3d root = Eigen::Vector3d::Zero();
  for (Eigen::SparseMatrix<float, Eigen::RowMajor>::InnerIterator it(body.j_regressor, 0); it;
       ++it) {
    const int v = static_cast<int>(it.col());
    for (int a = 0; a < 3; ++a) {
      double x = body.v_template(v, a);
      for (size_t k = 0; k < shape.size(); ++k) x += body.shapedirs(3 * v + a, k) * shape[k];
      root(a) += it.value() * x;
    }
  }
  return root;
}

}  // namespace

absl::StatusOr<MotionClip> ParseAmass(const NpzArrays& arrays, absl::string_view source,
                                      const BodyModel& body, const AmassOptions& options,
                                      AmassInfo* info) {
  SMD_ASSIGN_OR_RETURN(const NpyArray* poses, Find(arrays, source, "poses"));
  SMD_ASSIGN_OR_RETURN(const NpyArray* trans, Find(arrays, source, "trans"));
  if (poses->ndim() != 2 || poses->shape[1] % 3 != 0 || poses->shape[1] / 3 < kSharedBodyJoints) {
    return absl::InvalidArgumentError(absl::StrCat(
        source, ": array 'poses' must be [frames, 3 * joints] with at least ",
        kSharedBodyJoints, " joints"));
  }
  const int frames = static_cast<int>(poses->shape[0]);
  const int source_joints = static_cast<int>(poses->shape[1] / 3);
  if (frames == 0) return absl::InvalidArgumentError(absl::StrCat(source, ": zero frames"));
  if (trans->ndim() != 2 || trans->shape[0] != frames || trans->shape[1] != 3) {
    return absl::InvalidArgumentError(absl::StrCat(
        source, ": array 'trans' must be [", frames, ", 3] to match 'poses'"));
  }
  const NpyArray* rate = nullptr;
  for (const char* name : {"mocap_framerate", "mocap_frame_rate"}) {
    if (auto it = arrays.find(name); it != arrays.end()) rate = &it->second;
  }
  if (rate == nullptr) {
    return absl::InvalidArgumentError(absl::StrCat(source, ": missing array 'mocap_framerate'"));
  }
  const std::vector<double> rate_values = rate->ToDouble();
  if (rate_values.size() != 1 || !(rate_values[0] > 0) || !std::isfinite(rate_values[0])) {
    return absl::InvalidArgumentError(
        absl::StrCat(source, ": 'mocap_framerate' must be one positive number (Hz)"));
  }
  std::vector<double> betas;
  if (auto it = arrays.find("betas"); it != arrays.end()) {
    if (it->second.ndim() != 1) {
      return absl::InvalidArgumentError(absl::StrCat(source, ": array 'betas' must be 1-D"));
    }
    betas = it->second.ToDouble();
    SMD_RETURN_IF_ERROR(CheckFinite(betas, source, "betas"));
  }
  const std::vector<double> pose_values = poses->ToDouble();
  const std::vector<double> trans_values = trans->ToDouble();
  SMD_RETURN_IF_ERROR(CheckFinite(pose_values, source, "poses"));
  SMD_RETURN_IF_ERROR(CheckFinite(trans_values, source, "trans"));

  MotionClip clip;
  clip.body_model_id = body.id;
  clip.fps = rate_values[0];
  const size_t shape_size = std::min<size_t>(betas.size(), body.num_shape_components());
  clip.shape.assign(betas.begin(), betas.begin() + shape_size);
  const int joints = body.num_joints();
  const int copied = source_joints == joints ? joints : std::min(kSharedBodyJoints, joints);
  clip.joint_rotations = RowMatrixXf::Zero(frames, 3 * joints);
  clip.root_translation.resize(frames, 3);
  const Eigen::Vector3d j0 = RestRoot(body, clip.shape);
  // Z-up to Y-up: -90 degrees about X.
  const Eigen::Matrix3d axes =
      Eigen::AngleAxisd(options.z_up_to_y_up ? -M_PI / 2 : 0.0, Eigen::Vector3d::UnitX())
          .toRotationMatrix();
  for (int f = 0; f < frames; ++f) {
    const double* p = pose_values.data() + static_cast<size_t>(f) * 3 * source_joints;
    for (int k = 0; k < 3 * copied; ++k) clip.joint_rotations(f, k) = static_cast<float>(p[k]);
    const Eigen::Vector3d root(p[0], p[1], p[2]);
    const double angle = root.norm();
    const Eigen::Matrix3d r =
        angle > 1e-12 ? Eigen::AngleAxisd(angle, root / angle).toRotationMatrix()
                      : Eigen::Matrix3d::Identity();
    const Eigen::AngleAxisd turned(axes * r);
    clip.joint_rotations.block<1, 3>(f, 0) = (turned.angle() * turned.axis()).cast<float>().transpose();
    const Eigen::Vector3d t(trans_values[3 * f], trans_values[3 * f + 1], trans_values[3 * f + 2]);
    clip.root_translation.row(f) = (axes * (j0 + t) - j0).cast<float>().transpose();
  }
  if (info != nullptr) {
    info->gender.clear();
    if (auto it = arrays.find("gender"); it != arrays.end() && it->second.dtype == NpyDtype::kUnicode) {
      // AMASS writes np.array('female'): a '<U6' scalar.
      const std::vector<std::string> strings = it->second.ToStrings();
      if (!strings.empty()) info->gender = strings[0];
    } else if (it != arrays.end() && it->second.dtype == NpyDtype::kUInt8) {
      info->gender.assign(it->second.data);
      while (!info->gender.empty() && info->gender.back() == '\0') info->gender.pop_back();
    }
    info->source_fps = rate_values[0];
    info->source_joints = source_joints;
    info->source_shape_size = static_cast<int>(betas.size());
  }
  if (options.fps > 0 && std::abs(options.fps - clip.fps) > 1e-9) {
    clip = data_internal::ResampleClip(clip, options.fps);
  }
  return clip;
}

absl::StatusOr<MotionClip> ReadAmassFile(const std::string& path, const BodyModel& body,
                                         const AmassOptions& options, AmassInfo* info) {
  SMD_ASSIGN_OR_RETURN(const NpzArrays arrays, ReadNpz(path));
  SMD_ASSIGN_OR_RETURN(MotionClip clip, ParseAmass(arrays, path, body, options, info));
  const std::filesystem::path p(path);
  const std::string subject = p.parent_path().filename().string();
  clip.id = absl::StrCat("amass/", subject, "/", p.stem().string());
  clip.subject = absl::StrCat("amass/", subject);
  return clip;
}

}  // namespace smd
