#include "core/export/motion_bvh.h"

#include <cmath>
#include <vector>

#include <Eigen/Geometry>
#include <Eigen/SVD>

#include "absl/strings/str_cat.h"
#include "core/motion/bvh_writer.h"
#include "core/util/status_macros.h"

namespace smd {
namespace {

constexpr double kCentimetres = 100.0;
constexpr double kEndSiteMetres = 0.05;
constexpr double kDegrees = 180.0 / 3.14159265358979323846;

Eigen::Vector3d Joint(const MeshMotion::Rows& rows, int f, int j) {
  return rows.block<1, 3>(f, 3 * j).transpose().cast<double>();
}

// The rotation R minimising sum |R a_i - b_i|^2 (Kabsch, with the reflection removed).
Eigen::Matrix3d BestRotation(const std::vector<Eigen::Vector3d>& a,
                             const std::vector<Eigen::Vector3d>& b) {
  Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < a.size(); ++i) h += a[i] * b[i].transpose();
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1.0 : 1.0;
  return svd.matrixV() * d * svd.matrixU().transpose();
}

absl::Status Validate(const MeshMotion& m) {
  const int joints = m.num_joints();
  if (m.joints.rows() == 0 || joints == 0) return absl::InvalidArgumentError("BVH export: the motion has no joints");
  if (static_cast<int>(m.parents.size()) != joints || static_cast<int>(m.joint_names.size()) != joints) {
    return absl::InvalidArgumentError(absl::StrCat("BVH export: ", joints, " joints but ", m.parents.size(),
                                                   " parents and ", m.joint_names.size(), " names"));
  }
  if (!(m.fps > 0)) return absl::InvalidArgumentError(absl::StrCat("BVH export: fps ", m.fps, " <= 0"));
  if (m.parents[0] != -1) return absl::InvalidArgumentError("BVH export: joint 0 is not the root");
  for (int j = 1; j < joints; ++j) {
    if (m.parents[j] < 0 || m.parents[j] >= j) {
      return absl::InvalidArgumentError(absl::StrCat("BVH export: joint ", j, " (", m.joint_names[j],
                                                     ") has parent ", m.parents[j], ", not an earlier joint"));
    }
  }
  if (m.rest_joints.size() != 0 && m.rest_joints.size() != 3 * joints) {
    return absl::InvalidArgumentError(absl::StrCat("BVH export: rest_joints has ", m.rest_joints.size(),
                                                   " values for ", joints, " joints"));
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<BvhMotion> MotionToBvh(const MeshMotion& m) {
  SMD_RETURN_IF_ERROR(Validate(m));
  const int frames = static_cast<int>(m.joints.rows()), joints = m.num_joints();
  const MeshMotion::Rows& rest_rows = m.rest_joints.size() != 0 ? m.rest_joints : m.joints;
  std::vector<std::vector<int>> children(joints);
  for (int j = 1; j < joints; ++j) children[m.parents[j]].push_back(j);

  // Rest bones: the rest pose's directions at the mean lengths over the frames (metres).
  std::vector<Eigen::Vector3d> bone(joints, Eigen::Vector3d::Zero());
  for (int j = 1; j < joints; ++j) {
    double length = 0;
    for (int f = 0; f < frames; ++f) length += (Joint(m.joints, f, j) - Joint(m.joints, f, m.parents[j])).norm();
    length /= frames;
    Eigen::Vector3d dir = Joint(rest_rows, 0, j) - Joint(rest_rows, 0, m.parents[j]);
    dir = dir.norm() > 1e-9 ? Eigen::Vector3d(dir.normalized()) : Eigen::Vector3d::UnitY();
    bone[j] = length * dir;
  }

  BvhMotion bvh;
  bvh.frame_time = 1.0 / m.fps;
  int channel = 0;
  std::vector<int> bvh_index(joints);
  for (int j = 0; j < joints; ++j) {
    BvhJoint joint;
    joint.name = m.joint_names[j];
    joint.parent = j == 0 ? -1 : bvh_index[m.parents[j]];
    joint.offset = kCentimetres * (j == 0 ? Joint(rest_rows, 0, 0) : bone[j]);
    joint.channels = {BvhChannel::kXposition, BvhChannel::kYposition, BvhChannel::kZposition};
    for (BvhChannel c : {BvhChannel::kZrotation, BvhChannel::kXrotation, BvhChannel::kYrotation}) {
      joint.channels.push_back(c);
    }
    joint.first_channel = channel;
    channel += static_cast<int>(joint.channels.size());
    bvh_index[j] = static_cast<int>(bvh.joints.size());
    bvh.joints.push_back(joint);
    if (children[j].empty()) {
      BvhJoint end;
      end.name = joint.name + "_end";
      end.parent = bvh_index[j];
      const Eigen::Vector3d dir = j == 0 ? Eigen::Vector3d::UnitY() : Eigen::Vector3d(bone[j].normalized());
      end.offset = kCentimetres * kEndSiteMetres * dir;
      end.end_site = true;
      end.first_channel = channel;
      bvh.joints.push_back(end);
    }
  }
  // FormatBvh writes depth-first; joints were added in index order, which is depth-first
  // only for some skeletons, so the columns are addressed through first_channel.
  bvh.values.resize(frames, channel);

  std::vector<Eigen::Matrix3d> global(joints);
  for (int f = 0; f < frames; ++f) {
    for (int j = 0; j < joints; ++j) {
      const int parent = m.parents[j];
      const Eigen::Vector3d at = Joint(m.joints, f, j);
      const Eigen::Matrix3d parent_global = j == 0 ? Eigen::Matrix3d::Identity() : global[parent];
      const std::vector<int>& kids = children[j];
      if (kids.size() >= 2) {
        std::vector<Eigen::Vector3d> a, b;
        for (int c : kids) {
          a.push_back(bone[c]);
          b.push_back(Joint(m.joints, f, c) - at);
        }
        global[j] = BestRotation(a, b);
      } else if (kids.size() == 1) {
        const Eigen::Vector3d from = parent_global * bone[kids[0]];
        const Eigen::Vector3d to = Joint(m.joints, f, kids[0]) - at;
        global[j] = Eigen::Quaterniond::FromTwoVectors(from, to).toRotationMatrix() * parent_global;
      } else {
        global[j] = parent_global;
      }
      // The joint's translation in its parent's frame: exactly where the motion has it
      // (the root's is its world position).
      const Eigen::Vector3d translation =
          j == 0 ? at : Eigen::Vector3d(parent_global.transpose() * (at - Joint(m.joints, f, parent)));
      const Eigen::Matrix3d local = parent_global.transpose() * global[j];
      const Eigen::Vector3d zxy = local.eulerAngles(2, 0, 1) * kDegrees;
      int col = bvh.joints[bvh_index[j]].first_channel;
      for (int c = 0; c < 3; ++c) bvh.values(f, col++) = kCentimetres * translation(c);
      for (int c = 0; c < 3; ++c) bvh.values(f, col++) = zxy(c);
    }
  }
  return bvh;
}

absl::Status WriteMotionBvh(const MeshMotion& motion, const std::string& path) {
  SMD_ASSIGN_OR_RETURN(BvhMotion bvh, MotionToBvh(motion));
  return WriteBvh(bvh, path);
}

}  // namespace smd
