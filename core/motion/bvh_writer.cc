#include "core/motion/bvh_writer.h"

#include <cmath>
#include <functional>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/util/file_util.h"
#include "core/util/status_macros.h"

namespace smd {
namespace {

const char* ChannelName(BvhChannel c) {
  switch (c) {
    case BvhChannel::kXposition: return "Xposition";
    case BvhChannel::kYposition: return "Yposition";
    case BvhChannel::kZposition: return "Zposition";
    case BvhChannel::kXrotation: return "Xrotation";
    case BvhChannel::kYrotation: return "Yrotation";
    case BvhChannel::kZrotation: return "Zrotation";
  }
  return "?";
}

std::string Offset(const Eigen::Vector3d& o) {
  return absl::StrFormat("OFFSET %.6f %.6f %.6f", o.x(), o.y(), o.z());
}

}  // namespace

absl::StatusOr<std::string> FormatBvh(const BvhMotion& motion) {
  const int n = static_cast<int>(motion.joints.size());
  std::vector<std::vector<int>> children(n);
  int root = -1, channels = 0;
  for (int j = 0; j < n; ++j) {
    const BvhJoint& joint = motion.joints[j];
    channels += static_cast<int>(joint.channels.size());
    if (joint.parent < 0) {
      if (root >= 0) return absl::InvalidArgumentError("BVH: more than one root joint");
      root = j;
    } else if (joint.parent >= j) {
      return absl::InvalidArgumentError(absl::StrCat("BVH: joint ", joint.name, " comes before its parent"));
    } else {
      if (motion.joints[joint.parent].end_site) {
        return absl::InvalidArgumentError(absl::StrCat("BVH: End Site ", motion.joints[joint.parent].name, " has children"));
      }
      children[joint.parent].push_back(j);
    }
    if (joint.end_site && !joint.channels.empty()) {
      return absl::InvalidArgumentError(absl::StrCat("BVH: End Site ", joint.name, " has channels"));
    }
  }
  if (root < 0) return absl::InvalidArgumentError("BVH: no root joint");
  if (motion.values.cols() != channels) {
    return absl::InvalidArgumentError(absl::StrCat("BVH: ", motion.values.cols(), " value columns for ",
                                                   channels, " channels"));
  }
  if (!motion.values.allFinite()) return absl::InvalidArgumentError("BVH: a value is not finite");
  if (!(motion.frame_time > 0)) return absl::InvalidArgumentError("BVH: frame time <= 0");

  std::string out = "HIERARCHY\n";
  std::vector<int> order;  // joints in the nesting order: the MOTION columns follow it
  std::function<void(int, int)> write = [&](int j, int depth) {
    const BvhJoint& joint = motion.joints[j];
    const std::string indent(2 * depth, ' ');
    if (joint.end_site) {
      absl::StrAppend(&out, indent, "End Site\n", indent, "{\n", indent, "  ", Offset(joint.offset),
                      "\n", indent, "}\n");
      return;
    }
    order.push_back(j);
    absl::StrAppend(&out, indent, depth == 0 ? "ROOT " : "JOINT ", joint.name, "\n", indent, "{\n",
                    indent, "  ", Offset(joint.offset), "\n");
    absl::StrAppend(&out, indent, "  CHANNELS ", joint.channels.size());
    for (BvhChannel c : joint.channels) absl::StrAppend(&out, " ", ChannelName(c));
    absl::StrAppend(&out, "\n");
    for (int c : children[j]) write(c, depth + 1);
    absl::StrAppend(&out, indent, "}\n");
  };
  write(root, 0);
  absl::StrAppend(&out, "MOTION\nFrames: ", motion.num_frames(), "\n",
                  absl::StrFormat("Frame Time: %.8f\n", motion.frame_time));
  for (int f = 0; f < motion.num_frames(); ++f) {
    bool first = true;
    for (int j : order) {
      const BvhJoint& joint = motion.joints[j];
      for (size_t c = 0; c < joint.channels.size(); ++c) {
        absl::StrAppend(&out, first ? "" : " ",
                        absl::StrFormat("%.6f", motion.values(f, joint.first_channel + c)));
        first = false;
      }
    }
    absl::StrAppend(&out, "\n");
  }
  return out;
}

absl::Status WriteBvh(const BvhMotion& motion, const std::string& path) {
  SMD_ASSIGN_OR_RETURN(std::string text, FormatBvh(motion));
  return WriteFileAtomically(path, text);
}

}  // namespace smd
