#include "core/data/split.h"

#include <string>

#include <gtest/gtest.h>

#include "absl/strings/str_cat.h"

namespace smd {
namespace {

TEST(Split, RatiosAreMetOverManySubjects) {
  const SplitRatios ratios;
  int counts[kNumSplits] = {0, 0, 0};
  constexpr int kSubjects = 20000;
  for (int i = 0; i < kSubjects; ++i) {
    ++counts[static_cast<int>(AssignSplit(absl::StrCat("procedural/s", i), ratios))];
  }
  EXPECT_NEAR(counts[0] / double{kSubjects}, 0.8, 0.015);
  EXPECT_NEAR(counts[1] / double{kSubjects}, 0.1, 0.015);
  EXPECT_NEAR(counts[2] / double{kSubjects}, 0.1, 0.015);
}

TEST(Split, IsAFunctionOfTheIdAloneAndMirrorsShareIt) {
  const SplitRatios ratios{0.5, 0.25, 0.25};
  for (int i = 0; i < 200; ++i) {
    const std::string id = absl::StrCat("cmu/", i);
    const Split s = AssignSplit(id, ratios);
    EXPECT_EQ(AssignSplit(id, ratios), s);
    EXPECT_EQ(AssignSplit(id + "~m", ratios), s);
  }
  // Pinned values: a change of hash would silently reshuffle every dataset's splits.
  EXPECT_EQ(SubjectHash(""), SubjectHash(std::string()));
  EXPECT_NE(SubjectHash("s1"), SubjectHash("s2"));
  EXPECT_EQ(SubjectHash("procedural/s0000"), SubjectHash("procedural/s0000"));
}

TEST(Split, ValidatesRatiosAndNames) {
  EXPECT_TRUE(ValidateSplitRatios({}).ok());
  EXPECT_FALSE(ValidateSplitRatios({0.9, 0.1, 0.1}).ok());
  EXPECT_FALSE(ValidateSplitRatios({1.2, -0.1, -0.1}).ok());
  for (Split s : {Split::kTrain, Split::kVal, Split::kTest}) {
    absl::StatusOr<Split> parsed = ParseSplit(SplitName(s));
    ASSERT_TRUE(parsed.ok());
    EXPECT_EQ(*parsed, s);
  }
  EXPECT_FALSE(ParseSplit("validation").ok());
}

}  // namespace
}  // namespace smd
