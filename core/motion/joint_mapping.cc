#include "core/motion/joint_mapping.h"

#include <cctype>
#include <cmath>

#include <nlohmann/json.hpp>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "core/util/file_util.h"
#include "core/util/status_macros.h"

namespace smd {
namespace {

absl::StatusOr<Eigen::Vector3d> ParseAxis(const nlohmann::json& value, absl::string_view source,
                                          absl::string_view field) {
  if (!value.is_string()) {
    return absl::InvalidArgumentError(
        absl::StrCat(source, ": \"", field, "\" must be a string such as \"+y\""));
  }
  const std::string s = value.get<std::string>();
  if (s.size() == 2 && (s[0] == '+' || s[0] == '-')) {
    const double sign = s[0] == '+' ? 1.0 : -1.0;
    const char axis = static_cast<char>(std::tolower(static_cast<unsigned char>(s[1])));
    if (axis == 'x') return Eigen::Vector3d(sign, 0, 0);
    if (axis == 'y') return Eigen::Vector3d(0, sign, 0);
    if (axis == 'z') return Eigen::Vector3d(0, 0, sign);
  }
  return absl::InvalidArgumentError(absl::StrCat(
      source, ": \"", field, "\" is \"", s, "\"; expected one of +x, -x, +y, -y, +z, -z"));
}

}  // namespace

absl::StatusOr<JointMapping> ParseJointMapping(absl::string_view json_text,
                                               absl::string_view source) {
  const nlohmann::json doc = nlohmann::json::parse(json_text.begin(), json_text.end(), nullptr,
                                                   /*allow_exceptions=*/false);
  if (doc.is_discarded() || !doc.is_object()) {
    return absl::InvalidArgumentError(absl::StrCat(source, ": not a JSON object"));
  }
  JointMapping mapping;
  if (auto it = doc.find("name"); it != doc.end()) {
    if (!it->is_string()) {
      return absl::InvalidArgumentError(absl::StrCat(source, ": \"name\" must be a string"));
    }
    mapping.name = it->get<std::string>();
  } else {
    mapping.name = std::string(source);
  }
  if (auto it = doc.find("source_up"); it != doc.end()) {
    SMD_ASSIGN_OR_RETURN(mapping.source_up, ParseAxis(*it, source, "source_up"));
  }
  if (auto it = doc.find("source_forward"); it != doc.end()) {
    SMD_ASSIGN_OR_RETURN(mapping.source_forward, ParseAxis(*it, source, "source_forward"));
  }
  if (std::abs(mapping.source_up.dot(mapping.source_forward)) > 1e-9) {
    return absl::InvalidArgumentError(
        absl::StrCat(source, ": \"source_up\" and \"source_forward\" must be perpendicular"));
  }
  if (auto it = doc.find("rest_alignment"); it != doc.end()) {
    const std::string v = it->is_string() ? it->get<std::string>() : "";
    if (v == "none") {
      mapping.rest_alignment = RestAlignment::kNone;
    } else if (v == "bone_directions") {
      mapping.rest_alignment = RestAlignment::kBoneDirections;
    } else {
      return absl::InvalidArgumentError(absl::StrCat(
          source, ": \"rest_alignment\" must be \"none\" or \"bone_directions\""));
    }
  }
  if (auto it = doc.find("source_rest"); it != doc.end()) {
    const std::string v = it->is_string() ? it->get<std::string>() : "";
    if (v == "zero_rotations") {
      mapping.source_rest = SourceRest::kZeroRotations;
    } else if (v == "first_frame") {
      mapping.source_rest = SourceRest::kFirstFrame;
    } else {
      return absl::InvalidArgumentError(absl::StrCat(
          source, ": \"source_rest\" must be \"zero_rotations\" or \"first_frame\""));
    }
  }
  const auto joints = doc.find("joints");
  if (joints == doc.end() || !joints->is_object() || joints->empty()) {
    return absl::InvalidArgumentError(
        absl::StrCat(source, ": \"joints\" must be a non-empty object (target -> source)"));
  }
  for (auto it = joints->begin(); it != joints->end(); ++it) {
    std::vector<std::string> alternatives;
    if (it->is_string()) {
      alternatives.push_back(it->get<std::string>());
    } else if (it->is_array() && !it->empty()) {
      for (const nlohmann::json& name : *it) {
        if (!name.is_string()) {
          alternatives.clear();
          break;
        }
        alternatives.push_back(name.get<std::string>());
      }
    }
    if (alternatives.empty()) {
      return absl::InvalidArgumentError(
          absl::StrCat(source, ": joints.", it.key(),
                       " must be a source joint name or a non-empty list of names"));
    }
    mapping.joints.emplace_back(it.key(), std::move(alternatives));
  }
  return mapping;
}

absl::StatusOr<JointMapping> ReadJointMapping(const std::string& path) {
  SMD_ASSIGN_OR_RETURN(const std::string text, ReadFileToString(path));
  return ParseJointMapping(text, path);
}

absl::StatusOr<ResolvedJointMapping> ResolveJointMapping(const JointMapping& mapping,
                                                         const BvhMotion& bvh,
                                                         const BodyModel& body) {
  ResolvedJointMapping resolved;
  resolved.source_of_target.assign(body.num_joints(), -1);
  for (const auto& [target, alternatives] : mapping.joints) {
    int target_index = -1;
    for (int j = 0; j < body.num_joints(); ++j) {
      if (body.joint_names[j] == target) target_index = j;
    }
    if (target_index < 0) {
      return absl::InvalidArgumentError(absl::StrCat(
          "joint mapping '", mapping.name, "': target joint '", target,
          "' is not a joint of body '", body.id, "' (its joints: ",
          absl::StrJoin(body.joint_names, ", "), ")"));
    }
    int source_index = -1;
    for (const std::string& name : alternatives) {
      source_index = bvh.FindJoint(name);
      if (source_index >= 0) break;
    }
    if (source_index < 0) {
      std::vector<std::string> names;
      for (const BvhJoint& joint : bvh.joints) {
        if (!joint.end_site) names.push_back(joint.name);
      }
      return absl::InvalidArgumentError(absl::StrCat(
          "joint mapping '", mapping.name, "': none of the source joints [",
          absl::StrJoin(alternatives, ", "), "] for target joint '", target,
          "' is in the BVH (its joints: ", absl::StrJoin(names, ", "), ")"));
    }
    resolved.source_of_target[target_index] = source_index;
  }
  if (body.num_joints() == 0 || resolved.source_of_target[0] < 0) {
    return absl::InvalidArgumentError(absl::StrCat(
        "joint mapping '", mapping.name, "': the body's root joint '",
        body.num_joints() > 0 ? body.joint_names[0] : std::string("?"), "' is unmapped"));
  }
  // Rows are the source axes expressed in target axes: source right (up x forward) -> +X,
  // up -> +Y, forward -> +Z; an orthonormal, right-handed change of basis.
  const Eigen::Vector3d right = mapping.source_up.cross(mapping.source_forward);
  resolved.source_to_target.row(0) = right.transpose();
  resolved.source_to_target.row(1) = mapping.source_up.transpose();
  resolved.source_to_target.row(2) = mapping.source_forward.transpose();
  return resolved;
}

absl::StatusOr<const JointMapping*> ChooseJointMapping(const std::vector<JointMapping>& candidates,
                                                       const BvhMotion& bvh,
                                                       const BodyModel& body) {
  std::vector<std::string> errors;
  for (const JointMapping& candidate : candidates) {
    absl::StatusOr<ResolvedJointMapping> resolved = ResolveJointMapping(candidate, bvh, body);
    if (resolved.ok()) return &candidate;
    errors.push_back(std::string(resolved.status().message()));
  }
  return absl::NotFoundError(absl::StrCat("no joint mapping fits the BVH skeleton: ",
                                          absl::StrJoin(errors, "; ")));
}

}  // namespace smd
