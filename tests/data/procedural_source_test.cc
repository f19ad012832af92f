#include "core/data/procedural_source.h"

#include <set>

#include <gtest/gtest.h>

#include "core/body/procedural_body.h"
#include "tests/testing/procedural_bodies.h"
#include "core/motion/procedural_motion.h"

namespace smd {
namespace {

// The procedural body at its smallest resolution (about 2,000 vertices).
const BodyModel& SmallBody() { return testing::SharedProceduralBody(/*target_vertices=*/2000); }

TEST(ProceduralSource, EnumeratesSubjectsActionsAndRepetitions) {
  const BodyModel& body = SmallBody();
  ProceduralMotionSource source(body, {.num_subjects = 2, .clips_per_action = 2, .seed = 5});
  ASSERT_EQ(source.num_clips(), 2 * kNumActions * 2);
  EXPECT_EQ(source.ActionNames(), ActionNames());
  std::set<std::string> ids;
  for (int64_t i : {int64_t{0}, int64_t{1}, int64_t{2}, int64_t{21}, int64_t{39}}) {
    absl::StatusOr<MotionClip> clip = source.Clip(i);
    ASSERT_TRUE(clip.ok()) << clip.status();
    EXPECT_TRUE(ids.insert(clip->id).second);
    EXPECT_EQ(clip->subject, ProceduralMotionSource::SubjectId(static_cast<int>(i / 20)));
    EXPECT_EQ(clip->action, ActionNames()[(i % 20) / 2]);
    EXPECT_EQ(clip->fps, 20);
    EXPECT_GE(clip->captions.size(), 3u);
    EXPECT_EQ(clip->shape, source.SubjectShape(static_cast<int>(i / 20)));
  }
  EXPECT_EQ(source.Clip(40).status().code(), absl::StatusCode::kOutOfRange);
  absl::StatusOr<MotionClip> a = source.Clip(3), b = source.Clip(3);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a->joint_rotations, b->joint_rotations);
}

TEST(ProceduralSource, ShapesAreUniformInRangeAndStableWhenSubjectsAreAdded) {
  const BodyModel& body = SmallBody();
  ProceduralMotionSource few(body, {.num_subjects = 3, .seed = 9});
  ProceduralMotionSource many(body, {.num_subjects = 300, .seed = 9});
  EXPECT_EQ(few.SubjectShape(2), many.SubjectShape(2));
  EXPECT_NE(many.SubjectShape(1), many.SubjectShape(2));
  for (int s = 0; s < 300; ++s) {
    const std::vector<float> shape = many.SubjectShape(s);
    ASSERT_EQ(shape.size(), body.shape_components.size());
    for (size_t j = 0; j < shape.size(); ++j) {
      EXPECT_GE(shape[j], body.shape_components[j].min_value);
      EXPECT_LE(shape[j], body.shape_components[j].max_value);
    }
  }
}

}  // namespace
}  // namespace smd
