// GroundMeshMotion: the contact grounding of retargeted clips, applied to a generated
// mesh sequence (core/motion/clip_grounding.h).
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

// A planted procedural walk as a MeshMotion, as a model would return it.
MeshMotion WalkMeshes(const BodyModel& body) {
  MotionClip clip = *GenerateProceduralClip(
      body, SampleProceduralSpec(Action::kWalk, std::vector<float>(body.num_shape_components(), 0), 5));
  BodyModelTensors tensors = *BodyModelTensors::Create(body, torch::kCPU);
  PosedClip posed = *PoseClip(tensors, clip);
  MeshMotion m;
  m.fps = clip.fps;
  m.vertices = posed.vertices;
  m.joints = MeshMotion::Rows::Zero(posed.num_frames(), 3);
  m.root_translation = posed.root_position;
  return m;
}

TEST(GroundMeshMotion, PutsFloatingAndSinkingFeetBackOnTheGround) {
  const BodyModel& body = testing::SharedProceduralBody(2000);
  const FootVertexSets feet = FootVertices(body);
  MeshMotion m = WalkMeshes(body);
  const PhysicalMetrics before = *ComputePhysicalMetrics(m.vertices, m.num_vertices(), {feet.left, feet.right});
  // A model's error: the whole body 4 cm up, drifting by +-3 cm over the clip.
  for (int f = 0; f < m.num_frames(); ++f) {
    const float error = 0.04f + 0.03f * std::sin(0.1f * f);
    for (int v = 0; v < m.num_vertices(); ++v) m.vertices(f, v * 3 + 1) += error;
    m.joints(f, 1) += error;
    m.root_translation(f, 1) += error;
  }
  const PhysicalMetrics lifted = *ComputePhysicalMetrics(m.vertices, m.num_vertices(), {feet.left, feet.right});
  ASSERT_GT(lifted.floating_mm, 20.0);
  const MeshMotion raised = m;
  absl::StatusOr<ContactGroundingReport> report = GroundMeshMotion({}, &m);
  ASSERT_TRUE(report.ok()) << report.status();
  EXPECT_GT(report->contact_frames, m.num_frames() / 2);
  const PhysicalMetrics after = *ComputePhysicalMetrics(m.vertices, m.num_vertices(), {feet.left, feet.right});
  EXPECT_LT(after.floating_mm, before.floating_mm + 5.0);
  EXPECT_LT(after.max_penetration_mm, 1e-3);  // never pushed below the ground
  // A vertical shift per frame, the same for vertices, joints and the root.
  for (int f = 0; f < m.num_frames(); ++f) {
    const float shift = raised.vertices(f, 1) - m.vertices(f, 1);
    EXPECT_NEAR(raised.vertices(f, 3 * 100 + 1) - m.vertices(f, 3 * 100 + 1), shift, 1e-5f);
    EXPECT_NEAR(raised.joints(f, 1) - m.joints(f, 1), shift, 1e-5f);
    EXPECT_NEAR(raised.root_translation(f, 1) - m.root_translation(f, 1), shift, 1e-5f);
    EXPECT_EQ(raised.vertices(f, 0), m.vertices(f, 0));
  }
}

TEST(TrackLowestVertex, SpeedIsHorizontal) {
  // A planted foot's lowest vertex rises and sinks as the foot rolls and with retargeting
  // error (up to 1.5 m/s in a run at 20 fps) but barely slides; a swinging foot slides.
  // The contact test uses the horizontal speed, so only the sliding vertex is fast.
  const auto motion = [](float dx, float dy) {
    MeshMotion m;
    m.fps = 20;
    m.vertices = MeshMotion::Rows::Zero(5, 6);
    for (int f = 0; f < 5; ++f) {
      m.vertices(f, 0) = dx * f;
      m.vertices(f, 1) = (f % 2) * dy;  // vertex 0, the lowest, bobbing or sliding
      m.vertices(f, 4) = 1.0f;          // vertex 1, a metre up
    }
    return m;
  };
  absl::StatusOr<LowestVertexTrack> bobbing = TrackLowestVertex(motion(0.0f, 0.04f));
  absl::StatusOr<LowestVertexTrack> sliding = TrackLowestVertex(motion(0.08f, 0.0f));
  ASSERT_TRUE(bobbing.ok() && sliding.ok());
  for (int f = 0; f < 5; ++f) {
    EXPECT_NEAR(bobbing->speed[f], 0.0f, 1e-6f) << f;  // 0.8 m/s vertically
    EXPECT_NEAR(sliding->speed[f], 1.6f, 1e-4f) << f;
  }
  ContactGroundingReport report;
  ContactGroundShift(*bobbing, 20, {}, &report);
  EXPECT_EQ(report.contact_frames, 5);
  ContactGroundShift(*sliding, 20, {}, &report);
  EXPECT_EQ(report.contact_frames, 0);
}

TEST(GroundMeshMotion, RejectsAnEmptyMotion) {
  MeshMotion empty;
  EXPECT_EQ(GroundMeshMotion({}, &empty).status().code(), absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace smd
