// A joint-name mapping from a source skeleton (a BVH file's) to a target BodyModel's
// skeleton, read from JSON, for retargeting (core/motion/bvh_retarget.h).
//
//   SMD_ASSIGN_OR_RETURN(JointMapping m, ReadJointMapping("models/retarget/cmu_daz_to_smpl.json"));
//   SMD_ASSIGN_OR_RETURN(ResolvedJointMapping r, ResolveJointMapping(m, bvh, body));
//
// File format:
//   {
//     "name": "cmu_daz_to_smpl",
//     "source_up": "+y", "source_forward": "+z",     // the source's axes (optional)
//     "rest_alignment": "none" | "bone_directions",   // optional, default "none"
//     "source_rest": "zero_rotations" | "first_frame", // optional, default "zero_rotations"
//     "joints": { "pelvis": "hip", "left_hip": ["lThigh", "LeftUpLeg"], ... }
//   }
// Each target joint names one source joint or a list of alternatives; the first one the
// BVH has is used, so one file can cover small naming variants. Target joints not listed
// are unmapped (they keep their parent's world rotation: identity local rotation).
//
// "source_rest" says which pose of the source is its rest T-pose: all rotation channels
// zero, or the file's first frame (CMU's conversions prepend a T-pose frame).
// "rest_alignment": "bone_directions" rotates each mapped target bone at rest onto the
// source bone's rest direction first (the minimal rotation), for targets whose rest pose
// is not the source's (MakeHuman's arms-down rest, the ASF skeleton's splayed legs).
#ifndef SMD_CORE_MOTION_JOINT_MAPPING_H_
#define SMD_CORE_MOTION_JOINT_MAPPING_H_

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/body/body_model.h"
#include "core/motion/bvh.h"

namespace smd {

enum class RestAlignment { kNone, kBoneDirections };
enum class SourceRest { kZeroRotations, kFirstFrame };

struct JointMapping {
  std::string name;
  // Source axes, unit vectors in source coordinates: which way is up and which way the
  // subject faces at rest. The target convention is +Y up, facing +Z.
  Eigen::Vector3d source_up{0, 1, 0};
  Eigen::Vector3d source_forward{0, 0, 1};
  RestAlignment rest_alignment = RestAlignment::kNone;
  SourceRest source_rest = SourceRest::kZeroRotations;
  // (target joint name, source joint alternatives), sorted by target name.
  std::vector<std::pair<std::string, std::vector<std::string>>> joints;
};

// Parses the JSON above. INVALID_ARGUMENT starting with `source` and naming the field for
// malformed JSON, a missing or empty "joints" object, a value that is not a string or a
// non-empty list of strings, an unknown axis ("+x", "-x", ... "-z" are accepted), up and
// forward not perpendicular, or an unknown "rest_alignment" / "source_rest".
absl::StatusOr<JointMapping> ParseJointMapping(absl::string_view json_text,
                                               absl::string_view source);
// Reads and parses a mapping file; NOT_FOUND if it does not exist.
absl::StatusOr<JointMapping> ReadJointMapping(const std::string& path);

// A mapping checked against one BVH skeleton and one body: indices instead of names.
struct ResolvedJointMapping {
  std::vector<int> source_of_target;  // [J]: BVH joint index, or -1 for unmapped
  Eigen::Matrix3d source_to_target = Eigen::Matrix3d::Identity();  // axis change
};

// INVALID_ARGUMENT naming the mapping and the joint when a target joint is not one of
// `body`'s joints, when none of a target joint's source alternatives is in `bvh`
// (listing the BVH's joint names), or when the body's root joint is unmapped.
absl::StatusOr<ResolvedJointMapping> ResolveJointMapping(const JointMapping& mapping,
                                                         const BvhMotion& bvh,
                                                         const BodyModel& body);

// The first mapping in `candidates` that resolves against `bvh` and `body` (e.g. the
// Daz-style and the ASF-style CMU mappings): auto-detection by joint names. NOT_FOUND
// listing each candidate's resolution error if none does.
absl::StatusOr<const JointMapping*> ChooseJointMapping(const std::vector<JointMapping>& candidates,
                                                       const BvhMotion& bvh,
                                                       const BodyModel& body);

}  // namespace smd

#endif  // SMD_CORE_MOTION_JOINT_MAPPING_H_
