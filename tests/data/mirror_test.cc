#include "core/data/mirror.h"

#include <gtest/gtest.h>

#include "core/body/body_forward.h"
#include "core/body/poses.h"
#include "core/body/procedural_body.h"
#include "tests/testing/procedural_bodies.h"
#include "tests/data/sine_motion.h"

namespace smd {
namespace {

// The procedural body at its smallest resolution (about 2,000 vertices).
const BodyModel& SmallBody() { return testing::SharedProceduralBody(/*target_vertices=*/2000); }

TEST(Mirror, FramesTwiceIsExactlyTheOriginal) {
  const BodyModel& body = SmallBody();
  FrameBatch frames = FrameBatch::Random(3, body.num_vertices() * 3);
  absl::StatusOr<FrameBatch> once = MirrorFrames(frames, body.vertex_mirror);
  ASSERT_TRUE(once.ok()) << once.status();
  EXPECT_GT((*once - frames).cwiseAbs().maxCoeff(), 0.1f);
  absl::StatusOr<FrameBatch> twice = MirrorFrames(*once, body.vertex_mirror);
  ASSERT_TRUE(twice.ok());
  EXPECT_EQ(*twice, frames);
}

TEST(Mirror, ClipTwiceIsExactlyTheOriginal) {
  const BodyModel& body = SmallBody();
  const MotionClip clip = testing::MakeSineClip(body, 4, 1, 10, 20);
  absl::StatusOr<MotionClip> once = MirrorMotionClip(clip, body.joint_mirror);
  ASSERT_TRUE(once.ok()) << once.status();
  EXPECT_EQ(once->subject, clip.subject + "~m");
  EXPECT_EQ(once->captions[0], "a person does a sway with the right arm");
  EXPECT_EQ(once->captions[1], "someone moves to the left");
  absl::StatusOr<MotionClip> twice = MirrorMotionClip(*once, body.joint_mirror);
  ASSERT_TRUE(twice.ok());
  EXPECT_EQ(twice->id, clip.id);
  EXPECT_EQ(twice->subject, clip.subject);
  EXPECT_EQ(twice->captions, clip.captions);
  EXPECT_EQ(twice->joint_rotations, clip.joint_rotations);
  EXPECT_EQ(twice->root_translation, clip.root_translation);
}

TEST(Mirror, MirroredMeshIsTheMeshOfTheMirroredPose) {
  // The procedural body is exactly symmetric, so reflecting its posed mesh (with the
  // vertex permutation) must give the mesh of the reflected pose.
  const BodyModel& body = SmallBody();
  absl::StatusOr<BodyModelTensors> tensors = BodyModelTensors::Create(body, c10::kCPU);
  ASSERT_TRUE(tensors.ok());
  Eigen::VectorXf shape = Eigen::VectorXf::Zero(body.num_shape_components());
  for (int i = 0; i < shape.size(); ++i) shape(i) = 0.8f * std::sin(1.0f + i);
  for (uint32_t seed : {1u, 2u, 3u}) {
    BodyPose pose = RandomPose(seed);
    pose.rotations.row(0) << 0.3f, 1.1f, -0.2f;
    pose.translation << 0.7f, 0.1f, -0.4f;
    absl::StatusOr<Vertices> v = PoseVertices(*tensors, shape, pose);
    ASSERT_TRUE(v.ok()) << v.status();
    const RowMatrixXf flat = Eigen::Map<const RowMatrixXf>(pose.rotations.data(), 1, 3 * 24);
    absl::StatusOr<RowMatrixXf> mflat = MirrorJointRotations(flat, body.joint_mirror);
    ASSERT_TRUE(mflat.ok());
    BodyPose mirrored;
    mirrored.rotations = Eigen::Map<const JointRotations>(mflat->data(), 24, 3);
    mirrored.translation = pose.translation;
    mirrored.translation.x() = -pose.translation.x();
    absl::StatusOr<Vertices> vm = PoseVertices(*tensors, shape, mirrored);
    ASSERT_TRUE(vm.ok());
    absl::StatusOr<FrameBatch> reflected =
        MirrorFrames(Eigen::Map<const FrameBatch>(v->data(), 1, v->size()), body.vertex_mirror);
    ASSERT_TRUE(reflected.ok());
    const FrameBatch expected = Eigen::Map<const FrameBatch>(vm->data(), 1, vm->size());
    EXPECT_LT((*reflected - expected).cwiseAbs().maxCoeff(), 1e-5f) << "seed " << seed;
    // And it is not a plain axis sign flip: without the permutation the limbs swap sides.
    FrameBatch flipped = Eigen::Map<const FrameBatch>(v->data(), 1, v->size());
    for (int i = 0; i < flipped.cols(); i += 3) flipped(0, i) = -flipped(0, i);
    EXPECT_GT((flipped - expected).cwiseAbs().maxCoeff(), 0.01f);
  }
}

TEST(Mirror, PosedClipMirrorsRootRows) {
  PosedClip posed;
  posed.vertices = FrameBatch::Random(2, 9);
  posed.root_position = RowMatrixXf::Random(2, 3);
  posed.root_rotation = RowMatrixXf::Random(2, 3);
  absl::StatusOr<PosedClip> m = MirrorPosedClip(posed, {0, 2, 1});
  ASSERT_TRUE(m.ok());
  EXPECT_EQ(m->root_position(1, 0), -posed.root_position(1, 0));
  EXPECT_EQ(m->root_position(1, 1), posed.root_position(1, 1));
  EXPECT_EQ(m->root_rotation(0, 0), posed.root_rotation(0, 0));
  EXPECT_EQ(m->root_rotation(0, 1), -posed.root_rotation(0, 1));
  EXPECT_EQ(m->root_rotation(0, 2), -posed.root_rotation(0, 2));
  EXPECT_EQ(m->vertices(0, 3), -posed.vertices(0, 6));
  EXPECT_EQ(MirrorPosedClip(posed, {0, 0, 1}).status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(MirrorPosedClip(posed, {}).status().code(), absl::StatusCode::kInvalidArgument);
}

TEST(Mirror, CaptionsSwapWholeWordsAndKeepCase) {
  EXPECT_EQ(MirrorCaption("Left foot forward, then turns right."),
            "Right foot forward, then turns left.");
  EXPECT_EQ(MirrorCaption("walks leftward in a clockwise circle"),
            "walks rightward in a counterclockwise circle");
  EXPECT_EQ(MirrorCaption("the leftover brightness"), "the leftover brightness");
  for (const char* c : {"turns left then right", "Left", "spins counterclockwise"}) {
    EXPECT_EQ(MirrorCaption(MirrorCaption(c)), c);
  }
  EXPECT_EQ(MirrorId("a"), "a~m");
  EXPECT_EQ(MirrorId("a~m"), "a");
  EXPECT_EQ(UnmirroredId("a~m"), "a");
}

}  // namespace
}  // namespace smd
