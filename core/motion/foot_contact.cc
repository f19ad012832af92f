#include "core/motion/foot_contact.h"

#include <string>

namespace smd {
namespace {

int FindJoint(const std::vector<std::string>& names, int num_joints, const std::string& name,
              int fallback) {
  for (int j = 0; j < num_joints; ++j) {
    if (j < static_cast<int>(names.size()) && names[j] == name) return j;
  }
  return fallback < num_joints ? fallback : -1;
}

std::vector<int> OneFoot(const BodyModel& body, int ankle, int foot) {
  std::vector<int> out;
  if (ankle < 0 || foot < 0 || body.num_vertices() == 0) return out;
  const float floor = body.v_template.col(1).minCoeff();
  // The ankle joint's height: the regressed rest joint of the template.
  const Eigen::MatrixXf ankle_pos = body.j_regressor.row(ankle) * body.v_template;  // [1, 3]
  const float cut = floor + 0.5f * (ankle_pos(0, 1) - floor);
  for (int v = 0; v < body.num_vertices(); ++v) {
    const float w = body.weights(v, ankle) + body.weights(v, foot);
    if (w > 0.5f && body.v_template(v, 1) <= cut) out.push_back(v);
  }
  return out;
}

}  // namespace

BothFootJoints FindFootJoints(const std::vector<std::string>& joint_names, int num_joints) {
  BothFootJoints j;
  j.left = {FindJoint(joint_names, num_joints, "left_ankle", 7),
            FindJoint(joint_names, num_joints, "left_foot", 10)};
  j.right = {FindJoint(joint_names, num_joints, "right_ankle", 8),
             FindJoint(joint_names, num_joints, "right_foot", 11)};
  return j;
}

FootVertexSets FootVertices(const BodyModel& body) {
  const BothFootJoints joints = FindFootJoints(body.joint_names, body.num_joints());
  FootVertexSets sets;
  sets.left = OneFoot(body, joints.left.ankle, joints.left.toes);
  sets.right = OneFoot(body, joints.right.ankle, joints.right.toes);
  return sets;
}

}  // namespace smd
