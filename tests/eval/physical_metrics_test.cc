#include "core/eval/physical_metrics.h"

#include <gtest/gtest.h>

#include "core/geometry/primitives.h"

namespace smd {
namespace {

using Frames = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// A unit "foot" (a small sphere) placed per frame at (x, y_lowest, 0).
Frames SphereFrames(const std::vector<Eigen::Vector2f>& x_and_lowest, const Mesh& sphere) {
  Frames frames(static_cast<Eigen::Index>(x_and_lowest.size()), sphere.num_vertices() * 3);
  const float bottom = sphere.vertices.col(1).minCoeff();
  for (size_t f = 0; f < x_and_lowest.size(); ++f) {
    for (int v = 0; v < sphere.num_vertices(); ++v) {
      frames(f, 3 * v) = sphere.vertices(v, 0) + x_and_lowest[f].x();
      frames(f, 3 * v + 1) = sphere.vertices(v, 1) - bottom + x_and_lowest[f].y();
      frames(f, 3 * v + 2) = sphere.vertices(v, 2);
    }
  }
  return frames;
}

std::vector<int> All(int n) {
  std::vector<int> all(n);
  for (int i = 0; i < n; ++i) all[i] = i;
  return all;
}

TEST(PhysicalMetrics, PlantedFootScoresZero) {
  const Mesh foot = MakeIcosphere(2, 0.05f);
  const Frames frames = SphereFrames({{0, 0}, {0, 0}, {0, 0}}, foot);
  absl::StatusOr<PhysicalMetrics> m = ComputePhysicalMetrics(frames, foot.num_vertices(), {All(foot.num_vertices())});
  ASSERT_TRUE(m.ok()) << m.status();
  EXPECT_NEAR(m->penetration_mm, 0, 1e-3);
  EXPECT_NEAR(m->floating_mm, 0, 1e-3);
  EXPECT_NEAR(m->skating_mm, 0, 1e-3);
  EXPECT_EQ(m->contact_steps, 2);
}

TEST(PhysicalMetrics, MeasuresSlidingPenetrationAndFloatingInMm) {
  const Mesh foot = MakeIcosphere(2, 0.05f);
  // Slides 1 cm per frame on the ground, then sinks 3 mm, then hovers 2 cm.
  const Frames frames = SphereFrames({{0, 0}, {0.01f, 0}, {0.02f, 0}, {0.02f, -0.003f}, {0.02f, 0.02f}}, foot);
  absl::StatusOr<PhysicalMetrics> m = ComputePhysicalMetrics(frames, foot.num_vertices(), {All(foot.num_vertices())});
  ASSERT_TRUE(m.ok());
  EXPECT_NEAR(m->max_skating_mm, 10.0, 1e-2);
  EXPECT_NEAR(m->max_penetration_mm, 3.0, 1e-2);
  EXPECT_NEAR(m->penetration_mm, 3.0 / 5, 1e-2);
  EXPECT_NEAR(m->max_floating_mm, 20.0, 1e-2);
  EXPECT_NEAR(m->floating_mm, 20.0 / 5, 1e-2);
  // The hovering frame has no contact: steps 0-1, 1-2, 2-3 only.
  EXPECT_EQ(m->contact_steps, 3);
  EXPECT_NEAR(m->skating_mm, (10 + 10 + 0) / 3.0, 0.05);
}

TEST(PhysicalMetrics, RejectsBadInput) {
  const Mesh foot = MakeIcosphere(1);
  const Frames frames = SphereFrames({{0, 0}}, foot);
  EXPECT_FALSE(ComputePhysicalMetrics(Frames(), 3, {}).ok());
  EXPECT_FALSE(ComputePhysicalMetrics(frames, foot.num_vertices() + 1, {}).ok());
  EXPECT_FALSE(ComputePhysicalMetrics(frames, foot.num_vertices(), {{foot.num_vertices()}}).ok());
}

}  // namespace
}  // namespace smd
