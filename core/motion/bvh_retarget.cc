#include "core/motion/bvh_retarget.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <optional>

#include <Eigen/Geometry>

#include "absl/strings/str_cat.h"
#include "core/motion/axis_angle.h"
#include "core/motion/clip_grounding.h"
#include "core/motion/motion_descriptions.h"
#include "core/util/status_macros.h"

namespace smd {
namespace {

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

// The leg above joint j as (hip, knee, ankle): going up from j, the first joint whose
// bone to its parent and whose parent's bone to its own parent are both longer than 15%
// of the skeleton's height (shin and thigh; toes and feet are shorter). False if none
// (a vertex of the trunk or arms), or if the hip would be the root.
bool LegAbove(const BodyModel& body, const std::vector<Eigen::Vector3d>& rest, int j,
              std::array<int, 3>* leg) {
  double lo = rest[0].y(), hi = rest[0].y();
  for (const Eigen::Vector3d& p : rest) {
    lo = std::min(lo, p.y());
    hi = std::max(hi, p.y());
  }
  const double min_bone = 0.15 * (hi - lo);
  for (int a = j; a > 0; a = body.parents[a]) {
    const int k = body.parents[a];
    if (k <= 0 || body.parents[k] <= 0) return false;
    const int h = body.parents[k];
    if ((rest[a] - rest[k]).norm() > min_bone && (rest[k] - rest[h]).norm() > min_bone) {
      *leg = {h, k, a};
      return true;
    }
  }
  return false;
}

// Raises, in every frame of `clip` whose lowest vertex is below y = 0, the leg that
// vertex belongs to (its skinning joint's LegAbove) by that depth: the ankle goes up
// through two-bone IK, the knee staying on its side of the hip-ankle line, and the foot
// keeps its orientation, so a landing foot meets the ground by bending the knee instead of
// lifting the whole body. Two passes (the other foot may be the lowest next). Vertices
// skinned partly above the ankle do not rise by the full depth; the caller lifts what
// is left by the root.
absl::Status RaiseSinkingFeet(const BodyModel& body, const BodyModelTensors& tensors,
                              MotionClip* clip) {
  const std::vector<Eigen::Vector3d> rest = RestJoints(body, clip->shape);
  const int num_joints = body.num_joints();
  bool raised = true;
  for (int pass = 0; pass < 2 && raised; ++pass) {
    SMD_ASSIGN_OR_RETURN(const LowestVertexTrack track, TrackLowestVertex(tensors, *clip));
    raised = false;  // a second pass only if this one raised a leg
    for (int f = 0; f < clip->num_frames(); ++f) {
      const double depth = -track.height[f];
      if (!(depth > 1e-4)) continue;
      Eigen::Index joint = 0;
      body.weights.row(track.vertex[f]).maxCoeff(&joint);
      std::array<int, 3> leg;
      if (!LegAbove(body, rest, static_cast<int>(joint), &leg)) continue;
      // Forward kinematics: global rotations and joint positions.
      std::vector<Eigen::Quaterniond> global(num_joints);
      std::vector<Eigen::Vector3d> position(num_joints);
      for (int j = 0; j < num_joints; ++j) {
        const Eigen::Quaterniond local = AxisAngleToQuaternion(
            clip->joint_rotations.block<1, 3>(f, 3 * j).transpose().cast<double>());
        if (j == 0) {
          global[0] = local;
          position[0] = rest[0] + clip->root_translation.row(f).transpose().cast<double>();
        } else {
          const int p = body.parents[j];
          global[j] = global[p] * local;
          position[j] = position[p] + global[p] * (rest[j] - rest[p]);
        }
      }
      const auto [h, k, a] = leg;
      const Eigen::Vector3d hip = position[h], knee = position[k], ankle = position[a];
      const double thigh = (knee - hip).norm(), shin = (ankle - knee).norm();
      const Eigen::Vector3d target = ankle + Eigen::Vector3d(0, depth, 0);
      const Eigen::Vector3d to_target = target - hip;
      const double reach = std::clamp(to_target.norm(), std::abs(thigh - shin) + 1e-6,
                                      thigh + shin - 1e-6);
      const Eigen::Vector3d u = to_target.normalized();
      Eigen::Vector3d side = (knee - hip) - (knee - hip).dot(u) * u;
      if (side.norm() < 1e-9) continue;  // a straight leg on the target line: no knee side
      side.normalize();
      const double cos_hip = (thigh * thigh + reach * reach - shin * shin) / (2 * thigh * reach);
      const double sin_hip = std::sqrt(std::max(0.0, 1 - cos_hip * cos_hip));
      const Eigen::Vector3d new_knee = hip + thigh * (cos_hip * u + sin_hip * side);
      const Eigen::Vector3d new_ankle = hip + reach * u;
      const Eigen::Quaterniond turn_hip = Eigen::Quaterniond::FromTwoVectors(knee - hip, new_knee - hip);
      const Eigen::Quaterniond turn_knee =
          Eigen::Quaterniond::FromTwoVectors(turn_hip * (ankle - knee), new_ankle - new_knee);
      const Eigen::Quaterniond hip_global = turn_hip * global[h];
      const Eigen::Quaterniond knee_global = turn_knee * turn_hip * global[k];
      const Eigen::Quaterniond locals[3] = {global[body.parents[h]].conjugate() * hip_global,
                                            hip_global.conjugate() * knee_global,
                                            knee_global.conjugate() * global[a]};
      for (int i = 0; i < 3; ++i) {
        clip->joint_rotations.block<1, 3>(f, 3 * leg[i]) =
            QuaternionToAxisAngle(locals[i].normalized()).cast<float>().transpose();
      }
      raised = true;
    }
  }
  return absl::OkStatus();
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
      // The root shift at contacts; then feet still below the ground are raised by their
      // legs (a root-only lift bounced the whole body by 4-7 cm where a foot landed), and
      // only what is left below is lifted by the root.
      const RowMatrixXf before = clip.root_translation;
      ContactGroundingOptions contact = options.contact;
      contact.lift_below_ground = false;
      SMD_ASSIGN_OR_RETURN(const ContactGroundingReport r,
                           GroundClipAtContacts(*tensors, contact, &clip));
      contact_frames = r.contact_frames;
      if (options.contact.lift_below_ground) {
        SMD_RETURN_IF_ERROR(RaiseSinkingFeet(body, *tensors, &clip));
        SMD_ASSIGN_OR_RETURN(const LowestVertexTrack left, TrackLowestVertex(*tensors, clip));
        for (int f = 0; f < clip.num_frames(); ++f) {
          clip.root_translation(f, 1) -= std::min(0.0f, left.height[f]);
        }
      }
      const Eigen::VectorXf lowered = before.col(1) - clip.root_translation.col(1);
      shift = lowered.mean();
      for (int f = 1; f < lowered.size(); ++f) {
        max_step = std::max<double>(max_step, std::abs(lowered(f) - lowered(f - 1)));
      }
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
