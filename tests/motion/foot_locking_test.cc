// LockPlantedFeet (core/motion/foot_locking.h): sliding stance feet are held still by
// moving the body; feet in the air and fast swing feet are left alone.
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

struct Walk {
  MeshMotion motion;
  std::vector<std::vector<int>> feet;
};

// A planted, grounded procedural walk, as smd's output would look without skating.
Walk GroundedWalk() {
  const BodyModel& body = testing::SharedProceduralBody(2000);
  MotionClip clip = *GenerateProceduralClip(
      body, SampleProceduralSpec(Action::kWalk, std::vector<float>(body.num_shape_components(), 0), 5));
  BodyModelTensors tensors = *BodyModelTensors::Create(body, torch::kCPU);
  PosedClip posed = *PoseClip(tensors, clip);
  Walk w;
  w.motion.fps = clip.fps;
  w.motion.vertices = posed.vertices;
  w.motion.joints = MeshMotion::Rows::Zero(posed.num_frames(), 3);
  w.motion.root_translation = posed.root_position;
  EXPECT_TRUE(GroundMeshMotion({}, &w.motion).ok());
  const FootVertexSets feet = FootVertices(body);
  w.feet = {feet.left, feet.right};
  return w;
}

double Skating(const Walk& w) {
  return ComputePhysicalMetrics(w.motion.vertices, w.motion.num_vertices(), w.feet)->skating_mm;
}

// Adds a horizontal drift of `per_frame` metres in x per frame to the whole body.
void Drift(double per_frame, MeshMotion* m) {
  for (int f = 0; f < m->num_frames(); ++f) {
    for (int v = 0; v < m->num_vertices(); ++v) m->vertices(f, 3 * v) += static_cast<float>(per_frame * f);
    m->root_translation(f, 0) += static_cast<float>(per_frame * f);
  }
}

TEST(LockPlantedFeet, RemovesSlidingOfPlantedFeet) {
  Walk walk = GroundedWalk();
  const double planted = Skating(walk);
  Walk sliding = walk;
  Drift(0.03, &sliding.motion);  // 3 cm per frame: 0.6 m/s of skating at 20 fps
  const double slid = Skating(sliding);
  ASSERT_GT(slid, planted + 15);

  absl::StatusOr<FootLockReport> report = LockPlantedFeet({}, sliding.feet, &sliding.motion);
  ASSERT_TRUE(report.ok()) << report.status();
  EXPECT_GT(report->planted_steps, sliding.motion.num_frames() / 2);
  EXPECT_LT(Skating(sliding), planted + 2.0) << "before " << slid << " mm, planted walk " << planted << " mm";
  // Heights are untouched, and the body moved with the corrections.
  EXPECT_TRUE(sliding.motion.vertices.col(1).isApprox(walk.motion.vertices.col(1)));
  const int last = sliding.motion.num_frames() - 1;
  EXPECT_NEAR(sliding.motion.vertices(last, 0) - walk.motion.vertices(last, 0),
              sliding.motion.root_translation(last, 0) - walk.motion.root_translation(last, 0), 1e-5);
}

TEST(LockPlantedFeet, LeavesFeetInTheAirAndFastFeetAlone) {
  Walk air = GroundedWalk();
  for (int f = 0; f < air.motion.num_frames(); ++f) {
    for (int v = 0; v < air.motion.num_vertices(); ++v) air.motion.vertices(f, 3 * v + 1) += 0.5f;
  }
  Drift(0.03, &air.motion);
  const MeshMotion before = air.motion;
  absl::StatusOr<FootLockReport> report = LockPlantedFeet({}, air.feet, &air.motion);
  ASSERT_TRUE(report.ok());
  EXPECT_EQ(report->planted_steps, 0);
  EXPECT_TRUE(air.motion.vertices.isApprox(before.vertices));

  Walk fast = GroundedWalk();
  Drift(0.2, &fast.motion);  // 4 m/s along the floor: a swing, not a stance
  const MeshMotion fast_before = fast.motion;
  ASSERT_TRUE(LockPlantedFeet({}, fast.feet, &fast.motion).ok());
  EXPECT_TRUE(fast.motion.vertices.isApprox(fast_before.vertices));
}

TEST(LockPlantedFeet, RejectsBadInput) {
  Walk walk = GroundedWalk();
  EXPECT_EQ(LockPlantedFeet({}, {{walk.motion.num_vertices()}}, &walk.motion).status().code(),
            absl::StatusCode::kInvalidArgument);
  MeshMotion empty;
  EXPECT_EQ(LockPlantedFeet({}, walk.feet, &empty).status().code(), absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace smd
