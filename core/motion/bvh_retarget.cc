#include "core/motion/bvh_retarget.h"

#include <cmath>
#include <filesystem>
#include <optional>

#include <Eigen/Geometry>

#include "absl/strings/str_cat.h"
#include "core/motion/clip_grounding.h"
#include "core/motion/motion_descriptions.h"
#include "core/util/status_macros.h"

namespace smd {
namespace {

// Axis-angle of a unit quaternion, the short way round (angle in [0, pi]).
Eigen::Vector3d QuaternionToAxisAngle(Eigen::Quaterniond q) {
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  const Eigen::Vector3d xyz = q.vec();
  const double s = xyz.norm();
  if (s < 1e-12) return 2.0 * xyz;  // first-order: angle ~ 2 |xyz|
  return (2.0 * std::atan2(s, q.w()) / s) * xyz;
}

// The target's rest joints [J, 3] for `shape`: regressor . (template + shapedirs . shape).
std::vector<Eigen::Vector3d> RestJoints(const BodyModel& body, const std::vector<float>& shape) {
  Eigen::VectorXf flat(body.num_vertices() * 3);
  for (int v = 0; v < body.num_vertices(); ++v) {
    for (int a = 0; a < 3; ++a) flat(3 * v + a) = body.v_template(v, a);
  }
  for (size_t k = 0; k < shape.size(); ++k) flat += body.shapedirs.col(k) * shape[k];
  std::vector<Eigen::Vector3d> joints(body.num_joints(), Eigen::Vector3d::Zero());
  for (int j = 0; j < body.j_regressor.outerSize(); ++j) {
    for (Eigen::SparseMatrix<float, Eigen::RowMajor>::InnerIterator it(body.j_regressor, j); it;
         ++it) {
      const int v = static_cast<int>(it.col());
      joints[j] += static_cast<double>(it.value()) *
                   Eigen::Vector3d(flat(3 * v), flat(3 * v + 1), flat(3 * v + 2));
    }
  }
  return joints;
}

}  // namespace

absl::StatusOr<MotionClip> RetargetBvh(const BvhMotion& bvh, const BodyModel& body,
                                       const JointMapping& mapping,
                                       const RetargetOptions& options, RetargetReport* report) {
  SMD_ASSIGN_OR_RETURN(const ResolvedJointMapping resolved, ResolveJointMapping(mapping, bvh, body));
  if (bvh.num_frames() < (options.drop_first_frame ? 2 : 1)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "RetargetBvh: the BVH has ", bvh.num_frames(), " frames; need at least ",
        options.drop_first_frame ? "2 (the first is dropped)" : "1"));
  }
  if (static_cast<int>(options.shape.size()) > body.num_shape_components()) {
    return absl::InvalidArgumentError(absl::StrCat(
        "RetargetBvh: ", options.shape.size(), " shape coefficients for body '", body.id,
        "' with ", body.num_shape_components()));
  }
  const int num_target = body.num_joints();
  const int num_source = static_cast<int>(bvh.joints.size());
  const Eigen::Matrix3d C = resolved.source_to_target;
  const Eigen::Quaterniond c_rot(C);

  // The source's rest pose, in target axes.
  std::vector<Eigen::Vector3d> rest_positions;
  std::vector<Eigen::Quaterniond> rest_rotations;
  if (mapping.source_rest == SourceRest::kFirstFrame) {
    rest_positions = BvhGlobalPositions(bvh, 0);
    rest_rotations = BvhGlobalRotations(bvh, 0);
  } else {
    BvhMotion zero = bvh;
    zero.values = Eigen::MatrixXd::Zero(1, bvh.values.cols());
    rest_positions = BvhGlobalPositions(zero, 0);
    rest_rotations.assign(num_source, Eigen::Quaterniond::Identity());
  }
  for (int s = 0; s < num_source; ++s) {
    rest_positions[s] = C * rest_positions[s];
    rest_rotations[s] = (c_rot * rest_rotations[s] * c_rot.conjugate()).normalized();
  }

  // Hip heights: from the root down to the lowest mapped target joint (an ankle or toe)
  // and its source joint, at rest.
  const std::vector<Eigen::Vector3d> target_rest = RestJoints(body, options.shape);
  int lowest = 0;
  for (int j = 0; j < num_target; ++j) {
    if (resolved.source_of_target[j] >= 0 && target_rest[j].y() < target_rest[lowest].y()) {
      lowest = j;
    }
  }
  const int source_root = resolved.source_of_target[0];
  const double target_hip = target_rest[0].y() - target_rest[lowest].y();
  const double source_hip =
      rest_positions[source_root].y() - rest_positions[resolved.source_of_target[lowest]].y();
  const bool need_hip_ratio = options.scale_root_to_body || options.metres_per_unit <= 0;
  if (need_hip_ratio && (!(target_hip > 1e-6) || !(source_hip > 1e-9))) {
    return absl::InvalidArgumentError(absl::StrCat(
        "RetargetBvh: degenerate rest skeleton for mapping '", mapping.name,
        "': hip height ", source_hip, " (source units) vs ", target_hip,
        " m (target), measured from the root to '", body.joint_names[lowest], "'"));
  }
  const double metres_per_unit =
      options.metres_per_unit > 0 ? options.metres_per_unit : target_hip / source_hip;
  const double root_scale = options.scale_root_to_body ? target_hip / source_hip : metres_per_unit;

  // Fixed rest alignment per mapped target joint: the minimal rotation taking the target
  // bone (joint -> mean of its mapped children) onto the source bone at rest. The root
  // is never aligned: its orientation is the facing convention.
  std::vector<Eigen::Quaterniond> align(num_target, Eigen::Quaterniond::Identity());
  if (mapping.rest_alignment == RestAlignment::kBoneDirections) {
    for (int j = 1; j < num_target; ++j) {
      const int s = resolved.source_of_target[j];
      if (s < 0) continue;
      Eigen::Vector3d target_end = Eigen::Vector3d::Zero(), source_end = Eigen::Vector3d::Zero();
      int children = 0;
      for (int c = j + 1; c < num_target; ++c) {
        const int sc = resolved.source_of_target[c];
        if (body.parents[c] != j || sc < 0 || sc == s) continue;
        target_end += target_rest[c];
        source_end += rest_positions[sc];
        ++children;
      }
      if (children == 0) continue;
      const Eigen::Vector3d dt = target_end / children - target_rest[j];
      const Eigen::Vector3d ds = source_end / children - rest_positions[s];
      if (dt.norm() < 1e-6 || ds.norm() < 1e-9) continue;
      align[j] = Eigen::Quaterniond::FromTwoVectors(dt, ds);
    }
  }

  BvhMotion motion = options.drop_first_frame ? DropFirstFrames(bvh, 1) : bvh;
  if (options.fps > 0 && std::abs(motion.fps() - options.fps) > 1e-9) {
    motion = ResampleBvh(motion, options.fps);
  }
  const int frames = motion.num_frames();

  MotionClip clip;
  clip.body_model_id = body.id;
  clip.fps = motion.fps();
  clip.shape = options.shape;
  clip.root_translation.resize(frames, 3);
  clip.joint_rotations.resize(frames, 3 * num_target);
  std::vector<Eigen::Quaterniond> target_world(num_target);
  for (int f = 0; f < frames; ++f) {
    const std::vector<Eigen::Quaterniond> world = BvhGlobalRotations(motion, f);
    for (int j = 0; j < num_target; ++j) {
      const int s = resolved.source_of_target[j];
      if (s >= 0) {
        const Eigen::Quaterniond g = c_rot * world[s] * c_rot.conjugate();
        target_world[j] = (g * rest_rotations[s].conjugate() * align[j]).normalized();
      } else {
        target_world[j] = target_world[body.parents[j]];
      }
      const Eigen::Quaterniond local =
          j == 0 ? target_world[0] : target_world[body.parents[j]].conjugate() * target_world[j];
      clip.joint_rotations.block<1, 3>(f, 3 * j) =
          QuaternionToAxisAngle(local).cast<float>().transpose();
    }
    const Eigen::Vector3d hip = C * BvhGlobalPositions(motion, f)[source_root];
    // The posed pelvis sits at rest joint 0 + translation.
    clip.root_translation.row(f) = (hip * root_scale - target_rest[0]).cast<float>().transpose();
  }

  double shift = 0, max_step = 0;
  int contact_frames = 0;
  if (options.ground) {
    std::optional<BodyModelTensors> owned;
    const BodyModelTensors* tensors = options.body_tensors;
    if (tensors == nullptr) {
      SMD_ASSIGN_OR_RETURN(owned, BodyModelTensors::Create(body, c10::Device(c10::kCPU)));
      tensors = &*owned;
    }
    if (options.contact_grounding) {
      SMD_ASSIGN_OR_RETURN(const ContactGroundingReport r,
                           GroundClipAtContacts(*tensors, options.contact, &clip));
      shift = r.mean_shift;
      contact_frames = r.contact_frames;
      max_step = r.max_step;
    } else {
      SMD_ASSIGN_OR_RETURN(const float s, GroundClip(*tensors, options.ground_percentile, &clip));
      shift = s;
    }
  }
  if (report != nullptr) {
    report->source_hip_height = source_hip;
    report->target_hip_height = target_hip;
    report->metres_per_unit = metres_per_unit;
    report->root_scale = root_scale;
    report->ground_shift = shift;
    report->contact_frames = contact_frames;
    report->max_ground_step = max_step;
  }
  return clip;
}

absl::StatusOr<MotionClip> ImportBvhFile(const std::string& path, const BodyModel& body,
                                         const JointMapping& mapping,
                                         const RetargetOptions& options,
                                         const std::map<std::string, std::string>* descriptions,
                                         RetargetReport* report) {
  SMD_ASSIGN_OR_RETURN(const BvhMotion bvh, ReadBvh(path));
  absl::StatusOr<MotionClip> clip = RetargetBvh(bvh, body, mapping, options, report);
  if (!clip.ok()) {
    return absl::Status(clip.status().code(), absl::StrCat(path, ": ", clip.status().message()));
  }
  const std::string stem = std::filesystem::path(path).stem().string();
  clip->id = absl::StrCat("bvh/", stem);
  clip->subject = absl::StrCat("bvh/", stem.substr(0, stem.find('_')));
  clip->action = "other";
  if (descriptions != nullptr) {
    if (auto it = descriptions->find(stem); it != descriptions->end()) {
      clip->captions.push_back(it->second);
      clip->action = ActionLabelFromDescription(it->second);
    }
  }
  return clip;
}

}  // namespace smd
