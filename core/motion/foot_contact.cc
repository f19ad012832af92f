#include "core/motion/foot_contact.h"

#include <string>

namespace smd {
namespace {

int FindJoint(const BodyModel& body, const std::string& name, int fallback) {
  for (int j = 0; j < body.num_joints(); ++j) {
    if (j < static_cast<int>(body.joint_names.size()) && body.joint_names[j] == name) return j;
  }
  return fallback < body.num_joints() ? fallback : -1;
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

FootVertexSets FootVertices(const BodyModel& body) {
  FootVertexSets sets;
  sets.left = OneFoot(body, FindJoint(body, "left_ankle", 7), FindJoint(body, "left_foot", 10));
  sets.right =
      OneFoot(body, FindJoint(body, "right_ankle", 8), FindJoint(body, "right_foot", 11));
  return sets;
}

}  // namespace smd
