// Which vertices of a body are its feet: the vertex sets the physical metrics measure
// skating on, and the dataset builder uses for contact labels.
//
//   FootVertexSets feet = FootVertices(body);
//   ComputePhysicalMetrics(frames, n, {feet.left, feet.right});
#ifndef SMD_CORE_MOTION_FOOT_CONTACT_H_
#define SMD_CORE_MOTION_FOOT_CONTACT_H_

#include <string>
#include <vector>

#include "core/body/body_model.h"

namespace smd {

struct FootVertexSets {
  std::vector<int> left, right;  // ascending vertex indices
};

// A vertex belongs to a foot when its skinning weight to that side's ankle and foot
// joints (SMPL names "left_ankle"/"left_foot", found by name, else SMPL's indices 7/10
// and 8/11) exceeds 0.5 and it lies in the lower half of the foot (template height at
// most 0.5 x the ankle joint's height above the template's lowest vertex): the sole and
// the lower sides, which touch the ground. Empty sets if the body has no such joints.
FootVertexSets FootVertices(const BodyModel& body);

// The joints a foot hangs from: its ankle and its toes ("left_foot" in SMPL).
struct FootJoints {
  int ankle = -1, toes = -1;  // -1: the skeleton has no such joint
};
struct BothFootJoints {
  FootJoints left, right;
};
// By SMPL's names, else SMPL's indices (7/10 left, 8/11 right) where the skeleton is that
// large: the lookup FootVertices uses.
BothFootJoints FindFootJoints(const std::vector<std::string>& joint_names, int num_joints);

}  // namespace smd

#endif  // SMD_CORE_MOTION_FOOT_CONTACT_H_
