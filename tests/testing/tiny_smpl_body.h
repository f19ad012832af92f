// A tiny BodyModel with SMPL's 24-joint skeleton (names, order, parents) for motion and
// data tests: one vertex at each joint of a 1.7 m T-pose (metres, +Y up, facing +Z, left
// at +X), each rigidly skinned to its joint, the regressor the identity, one shape
// component that does nothing. Enough to check rotations, translations and grounding.
//
//   BodyModel body = smd::testing::TinySmplBody();   // 24 vertices, 24 joints, S = 1
#ifndef SMD_TESTS_TESTING_TINY_SMPL_BODY_H_
#define SMD_TESTS_TESTING_TINY_SMPL_BODY_H_

#include <Eigen/Core>

#include "core/body/body_model.h"
#include "core/body/poses.h"

namespace smd::testing {

inline BodyModel TinySmplBody() {
  static const int kParents[kSmplNumJoints] = {-1, 0, 0, 0, 1, 2, 3, 4, 5, 6, 7, 8,
                                               9, 9, 9, 12, 13, 14, 16, 17, 18, 19, 20, 21};
  // The lowest joints are the toes at y = 0.02 m; ankles at 0.08 m; pelvis at 0.95 m.
  static const float kJoints[kSmplNumJoints][3] = {
      {0, 0.95f, 0},      {0.09f, 0.88f, 0},  {-0.09f, 0.88f, 0}, {0, 1.05f, 0},
      {0.09f, 0.50f, 0},  {-0.09f, 0.50f, 0}, {0, 1.18f, 0},      {0.09f, 0.08f, 0},
      {-0.09f, 0.08f, 0}, {0, 1.25f, 0},      {0.09f, 0.02f, 0.12f}, {-0.09f, 0.02f, 0.12f},
      {0, 1.48f, 0},      {0.07f, 1.40f, 0},  {-0.07f, 1.40f, 0}, {0, 1.58f, 0},
      {0.18f, 1.42f, 0},  {-0.18f, 1.42f, 0}, {0.45f, 1.42f, 0},  {-0.45f, 1.42f, 0},
      {0.70f, 1.42f, 0},  {-0.70f, 1.42f, 0}, {0.78f, 1.42f, 0},  {-0.78f, 1.42f, 0}};
  BodyModel body;
  body.id = "tiny-smpl";
  body.v_template.resize(kSmplNumJoints, 3);
  for (int j = 0; j < kSmplNumJoints; ++j) {
    body.v_template.row(j) << kJoints[j][0], kJoints[j][1], kJoints[j][2];
  }
  body.faces.resize(1, 3);
  body.faces << 0, 1, 2;
  body.shapedirs = Eigen::MatrixXf::Zero(3 * kSmplNumJoints, 1);
  body.j_regressor.resize(kSmplNumJoints, kSmplNumJoints);
  body.j_regressor.setIdentity();
  body.weights = Eigen::MatrixXf::Identity(kSmplNumJoints, kSmplNumJoints);
  body.parents.assign(kParents, kParents + kSmplNumJoints);
  for (const char* name : SmplJointNames()) body.joint_names.push_back(name);
  body.shape_components.push_back({"zero", "no effect", -2, 2});
  return body;
}

}  // namespace smd::testing

#endif  // SMD_TESTS_TESTING_TINY_SMPL_BODY_H_
