#include "core/data/canonical_motion.h"

#include <gtest/gtest.h>

#include "core/body/body_forward.h"
#include "core/body/procedural_body.h"
#include "tests/testing/procedural_bodies.h"
#include "core/spectral/spectral_basis.h"
#include "tests/data/sine_motion.h"
#include "tests/testing/synthetic_body.h"

namespace smd {
namespace {

// The procedural body at its smallest resolution (about 2,000 vertices).
const BodyModel& SmallBody() { return testing::SharedProceduralBody(/*target_vertices=*/2000); }

float MaxAbsDiff(const FrameBatch& a, const FrameBatch& b) {
  return (a - b).cwiseAbs().maxCoeff();
}

TEST(CanonicalMotion, CanonicaliseThenRestoreIsTheOriginalMesh) {
  const BodyModel& body = SmallBody();
  absl::StatusOr<BodyModelTensors> tensors = BodyModelTensors::Create(body, c10::kCPU);
  ASSERT_TRUE(tensors.ok()) << tensors.status();
  const MotionClip clip = testing::MakeSineClip(body, /*subject=*/2, /*action=*/2, 30, 20);
  absl::StatusOr<PosedClip> posed = PoseClip(*tensors, clip);
  ASSERT_TRUE(posed.ok()) << posed.status();
  absl::StatusOr<CanonicalFrames> canon = CanonicaliseFrames(*posed);
  ASSERT_TRUE(canon.ok()) << canon.status();
  absl::StatusOr<FrameBatch> world =
      RestoreFrames(canon->vertices, canon->root_position, canon->root_rotation);
  ASSERT_TRUE(world.ok()) << world.status();
  EXPECT_LT(MaxAbsDiff(*world, posed->vertices), 1e-5f);  // metres
}

TEST(CanonicalMotion, RootPositionIsThePosedPelvisAndRotationIsJointZeros) {
  const BodyModel& body = SmallBody();
  absl::StatusOr<BodyModelTensors> tensors = BodyModelTensors::Create(body, c10::kCPU);
  ASSERT_TRUE(tensors.ok());
  const MotionClip clip = testing::MakeSineClip(body, 1, 0, 5, 20);
  absl::StatusOr<PosedClip> posed = PoseClip(*tensors, clip);
  ASSERT_TRUE(posed.ok()) << posed.status();
  for (int f = 0; f < 5; ++f) {
    BodyPose pose;
    pose.rotations = Eigen::Map<const JointRotations>(clip.joint_rotations.row(f).data(),
                                                      body.num_joints(), 3);
    pose.translation = clip.root_translation.row(f).transpose();
    absl::StatusOr<Vertices> v = PoseVertices(
        *tensors, Eigen::Map<const Eigen::VectorXf>(clip.shape.data(), clip.shape.size()), pose);
    ASSERT_TRUE(v.ok());
    const FrameBatch one = Eigen::Map<const FrameBatch>(v->data(), 1, v->size());
    EXPECT_LT(MaxAbsDiff(one, posed->vertices.row(f)), 1e-5f);
    EXPECT_EQ(posed->root_rotation.row(f), clip.joint_rotations.row(f).leftCols(3));
  }
  // The pelvis is posed by the translation only: it is the rest pelvis plus translation.
  const Eigen::RowVector3f offset = posed->root_position.row(0) - clip.root_translation.row(0);
  for (int f = 1; f < 5; ++f) {
    EXPECT_LT((posed->root_position.row(f) - clip.root_translation.row(f) - offset).norm(), 1e-5f);
  }
}

TEST(CanonicalMotion, CanonicalMeshIgnoresRootRotationAndPosition) {
  // The same body pose under different root rotations and translations gives the same
  // canonical mesh: the root is fully separated.
  const BodyModel& body = SmallBody();
  absl::StatusOr<BodyModelTensors> tensors = BodyModelTensors::Create(body, c10::kCPU);
  ASSERT_TRUE(tensors.ok());
  MotionClip clip = testing::MakeSineClip(body, 0, 0, 4, 20);
  for (int f = 1; f < 4; ++f) {
    clip.joint_rotations.row(f).rightCols(3 * body.num_joints() - 3) =
        clip.joint_rotations.row(0).rightCols(3 * body.num_joints() - 3);
  }
  clip.joint_rotations.row(3).leftCols(3) << 0.4f, -2.0f, 0.7f;
  clip.root_translation.row(2) << 3.0f, 1.0f, -2.0f;
  absl::StatusOr<PosedClip> posed = PoseClip(*tensors, clip);
  ASSERT_TRUE(posed.ok());
  absl::StatusOr<CanonicalFrames> canon = CanonicaliseFrames(*posed);
  ASSERT_TRUE(canon.ok());
  for (int f = 1; f < 4; ++f) {
    EXPECT_LT(MaxAbsDiff(canon->vertices.row(f), canon->vertices.row(0)), 1e-5f) << f;
  }
}

TEST(CanonicalMotion, SampleLayoutAndSpectralRoundTripAtFullK) {
  // k = N on a small mesh: the transform is exact, so x0 restores the world meshes.
  const BodyModel body = testing::MakeSyntheticBody();
  absl::StatusOr<SpectralBasis> basis =
      ComputeSpectralBasis(body.TemplateMesh(), {.k = body.num_vertices()});
  ASSERT_TRUE(basis.ok()) << basis.status();
  absl::StatusOr<BodyModelTensors> tensors = BodyModelTensors::Create(body, c10::kCPU);
  ASSERT_TRUE(tensors.ok());
  const MotionClip clip = testing::MakeSineClip(body, 3, 1, 12, 20);
  absl::StatusOr<PosedClip> posed = PoseClip(*tensors, clip);
  ASSERT_TRUE(posed.ok()) << posed.status();
  absl::StatusOr<CanonicalFrames> canon = CanonicaliseFrames(*posed);
  ASSERT_TRUE(canon.ok());
  absl::StatusOr<MotionSample> x0 = EncodeMotionSample(*basis, *canon, /*first=*/2, /*count=*/8);
  ASSERT_TRUE(x0.ok()) << x0.status();
  const int k = basis->k();
  ASSERT_EQ(x0->k(), k);
  ASSERT_EQ(x0->num_frames(), 8);
  // Root rows: rotation as given; translation re-centred on the first frame in x and z.
  for (int f = 0; f < 8; ++f) {
    EXPECT_EQ((x0->rows.block<1, 3>(f, 3 * k)), (clip.joint_rotations.block<1, 3>(f + 2, 0)));
    EXPECT_NEAR(x0->rows(f, 3 * (k + 1) + 1), posed->root_position(f + 2, 1), 1e-6);
  }
  EXPECT_EQ(x0->rows(0, 3 * (k + 1)), 0.0f);
  EXPECT_EQ(x0->rows(0, 3 * (k + 1) + 2), 0.0f);
  absl::StatusOr<FrameBatch> world = RestoreWorldMesh(*basis, x0->rows, x0->ground_origin);
  ASSERT_TRUE(world.ok()) << world.status();
  EXPECT_LT(MaxAbsDiff(*world, posed->vertices.middleRows(2, 8)), 1e-5f);
}

TEST(CanonicalMotion, RejectsBadShapes) {
  const BodyModel body = testing::MakeSyntheticBody();
  absl::StatusOr<SpectralBasis> basis = ComputeSpectralBasis(body.TemplateMesh(), {.k = 8});
  ASSERT_TRUE(basis.ok());
  FrameBatch rows = FrameBatch::Zero(2, (basis->k() + 3) * 3);  // k' = k + 1
  EXPECT_EQ(RestoreWorldMesh(*basis, rows).status().code(), absl::StatusCode::kInvalidArgument);
  CanonicalFrames frames;
  frames.vertices = FrameBatch::Zero(3, body.num_vertices() * 3);
  frames.root_position = RowMatrixXf::Zero(3, 3);
  frames.root_rotation = RowMatrixXf::Zero(3, 3);
  EXPECT_EQ(EncodeMotionSample(*basis, frames, 2, 2).status().code(),
            absl::StatusCode::kInvalidArgument);
  MotionClip bad = testing::MakeSineClip(body, 0, 0, 3, 20);
  bad.shape.resize(99, 0.0f);
  absl::StatusOr<BodyModelTensors> tensors = BodyModelTensors::Create(body, c10::kCPU);
  ASSERT_TRUE(tensors.ok());
  EXPECT_EQ(PoseClip(*tensors, bad).status().code(), absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace smd
