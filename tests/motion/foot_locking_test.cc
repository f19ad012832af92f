// LockPlantedFeet (core/motion/foot_locking.h): sliding stance feet are held still by
// bending the legs, the root keeps its travel; feet in the air and fast swing feet are
// left alone.
#include "core/motion/foot_locking.h"

#include <cmath>

#include <gtest/gtest.h>
#include <torch/torch.h>

#include "core/data/canonical_motion.h"
#include "core/eval/physical_metrics.h"
#include "core/motion/clip_grounding.h"
#include "core/motion/foot_contact.h"
#include "core/motion/procedural_motion.h"
#include "tests/testing/procedural_bodies.h"

namespace smd {
namespace {

const BodyModel& Body() { return testing::SharedProceduralBody(2000); }

// The joints regressed from each frame's vertices, [F, J * 3].
MeshMotion::Rows Regress(const MeshMotion::Rows& vertices) {
  const BodyModel& body = Body();
  MeshMotion::Rows joints(vertices.rows(), 3 * body.num_joints());
  for (int f = 0; f < vertices.rows(); ++f) {
    Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor> v =
        Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>>(vertices.row(f).data(),
                                                                                   body.num_vertices(), 3);
    Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor> j = body.j_regressor * v;
    joints.row(f) = Eigen::Map<const Eigen::RowVectorXf>(j.data(), j.size());
  }
  return joints;
}

struct Walk {
  MeshMotion motion;
  LegRig rig;
  std::vector<std::vector<int>> feet;
};

// A planted, grounded procedural walk, as smd's output would look without skating.
Walk GroundedWalk() {
  const BodyModel& body = Body();
  MotionClip clip = *GenerateProceduralClip(
      body, SampleProceduralSpec(Action::kWalk, std::vector<float>(body.num_shape_components(), 0), 5));
  BodyModelTensors tensors = *BodyModelTensors::Create(body, torch::kCPU);
  PosedClip posed = *PoseClip(tensors, clip);
  Walk w;
  w.motion.fps = clip.fps;
  w.motion.vertices = posed.vertices;
  w.motion.root_translation = posed.root_position;
  w.motion.parents = body.parents;
  w.motion.joint_names = body.joint_names;
  EXPECT_TRUE(GroundMeshMotion({}, &w.motion).ok());
  w.motion.joints = Regress(w.motion.vertices);
  const FootVertexSets feet = FootVertices(body);
  w.feet = {feet.left, feet.right};
  w.rig = *MakeLegRig(body.parents, body.joint_names, body.weights, w.feet);
  return w;
}

double Skating(const Walk& w) {
  return ComputePhysicalMetrics(w.motion.vertices, w.motion.num_vertices(), w.feet)->skating_mm;
}

// Adds a horizontal drift of `per_frame` metres in x per frame to the whole body.
void Drift(double per_frame, MeshMotion* m) {
  for (int f = 0; f < m->num_frames(); ++f) {
    for (int v = 0; v < m->num_vertices(); ++v) m->vertices(f, 3 * v) += static_cast<float>(per_frame * f);
    for (int j = 0; j < m->num_joints(); ++j) m->joints(f, 3 * j) += static_cast<float>(per_frame * f);
    m->root_translation(f, 0) += static_cast<float>(per_frame * f);
  }
}

Eigen::Vector3f JointAt(const MeshMotion& m, int f, int j) {
  return Eigen::Vector3f(m.joints(f, 3 * j), m.joints(f, 3 * j + 1), m.joints(f, 3 * j + 2));
}

float Distance(const MeshMotion& m, int f, int a, int b) { return (JointAt(m, f, a) - JointAt(m, f, b)).norm(); }

TEST(LockPlantedFeet, HoldsSlidingStanceFeetAndKeepsTheRootsTravel) {
  Walk walk = GroundedWalk();
  const double planted = Skating(walk);
  Walk sliding = walk;
  Drift(0.015, &sliding.motion);  // 1.5 cm per frame: 0.3 m/s of skating at 20 fps
  const double slid = Skating(sliding);
  ASSERT_GT(slid, planted + 10);
  const MeshMotion before = sliding.motion;

  absl::StatusOr<FootLockReport> report = LockPlantedFeet({}, sliding.rig, &sliding.motion);
  ASSERT_TRUE(report.ok()) << report.status();
  const MeshMotion& after = sliding.motion;
  std::printf("skating %.1f mm planted, %.1f mm slid, %.1f mm locked; feet moved %.1f mm on average, "
              "%.1f at most; %d of %d foot frames out of reach\n",
              planted, slid, Skating(sliding), 1000 * report->mean_correction, 1000 * report->max_correction,
              report->unreached_frames, 2 * after.num_frames());
  EXPECT_GT(report->planted_steps, after.num_frames() / 2);
  EXPECT_GT(report->mean_correction, 0.01f);
  EXPECT_LT(report->unreached_frames, after.num_frames() / 10);
  EXPECT_LT(Skating(sliding), planted + 3.0) << "before " << slid << " mm, planted walk " << planted << " mm";
  // The root and the upper body are where they were; the legs kept their lengths.
  EXPECT_TRUE(after.root_translation.isApprox(before.root_translation));
  for (int f = 0; f < after.num_frames(); ++f) {
    for (const LegRig::Leg& leg : sliding.rig.legs) {
      EXPECT_NEAR(Distance(after, f, leg.hip, leg.knee), Distance(before, f, leg.hip, leg.knee), 1e-4);
      EXPECT_NEAR(Distance(after, f, leg.knee, leg.ankle), Distance(before, f, leg.knee, leg.ankle), 1e-4);
      EXPECT_LT((JointAt(after, f, leg.hip) - JointAt(before, f, leg.hip)).norm(), 1e-6f);
    }
    const int head = 15;
    EXPECT_LT((JointAt(after, f, head) - JointAt(before, f, head)).norm(), 1e-6f);
  }
  // The mesh went with the bones: its regressed joints are the moved joints.
  const MeshMotion::Rows regressed = Regress(after.vertices);
  for (int j = 0; j < after.num_joints(); ++j) {
    EXPECT_LT((regressed.middleCols(3 * j, 3) - after.joints.middleCols(3 * j, 3)).cwiseAbs().maxCoeff(), 0.01f)
        << after.joint_names[j];
  }
  // The soles moved along the floor: their heights hardly change.
  for (const std::vector<int>& sole : sliding.feet) {
    for (int v : sole) {
      EXPECT_LT((after.vertices.col(3 * v + 1) - before.vertices.col(3 * v + 1)).cwiseAbs().maxCoeff(), 0.002f);
    }
  }
}

TEST(LockPlantedFeet, LeavesFeetInTheAirAndFastFeetAlone) {
  Walk air = GroundedWalk();
  for (int f = 0; f < air.motion.num_frames(); ++f) {
    for (int v = 0; v < air.motion.num_vertices(); ++v) air.motion.vertices(f, 3 * v + 1) += 0.5f;
  }
  Drift(0.03, &air.motion);
  const MeshMotion before = air.motion;
  absl::StatusOr<FootLockReport> report = LockPlantedFeet({}, air.rig, &air.motion);
  ASSERT_TRUE(report.ok());
  EXPECT_EQ(report->planted_steps, 0);
  EXPECT_TRUE(air.motion.vertices.isApprox(before.vertices));

  Walk fast = GroundedWalk();
  Drift(0.2, &fast.motion);  // 4 m/s along the floor: a swing, not a stance
  const MeshMotion fast_before = fast.motion;
  ASSERT_TRUE(LockPlantedFeet({}, fast.rig, &fast.motion).ok());
  EXPECT_TRUE(fast.motion.vertices.isApprox(fast_before.vertices));
}

TEST(LockPlantedFeet, RejectsBadInput) {
  Walk walk = GroundedWalk();
  const BodyModel& body = Body();
  EXPECT_EQ(MakeLegRig(body.parents, body.joint_names, body.weights, {{body.num_vertices()}, {}}).status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(MakeLegRig(body.parents, body.joint_names, body.weights.leftCols(3), walk.feet).status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(MakeLegRig({-1, 0}, {"pelvis", "spine"}, body.weights.leftCols(2), walk.feet).status().code(),
            absl::StatusCode::kInvalidArgument);  // no legs
  MeshMotion empty;
  EXPECT_EQ(LockPlantedFeet({}, walk.rig, &empty).status().code(), absl::StatusCode::kInvalidArgument);
  MeshMotion no_joints = walk.motion;
  no_joints.joints.resize(0, 0);
  EXPECT_EQ(LockPlantedFeet({}, walk.rig, &no_joints).status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_TRUE(no_joints.vertices.isApprox(walk.motion.vertices));
}

}  // namespace
}  // namespace smd
