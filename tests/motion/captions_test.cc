// Captions: several distinct ones per clip, naming the action, with left/right matching
// the turn or the side used, and deterministic.
#include "core/motion/captions.h"

#include <algorithm>
#include <set>

#include <gtest/gtest.h>

#include "absl/strings/match.h"

namespace smd {
namespace {

bool MentionsAction(const std::string& caption, Action action) {
  for (const std::string& stem : ActionVerbStems(action)) {
    if (absl::StrContains(caption, stem)) return true;
  }
  return false;
}

TEST(Captions, DistinctMentionActionAndDeterministic) {
  for (int a = 0; a < kNumActions; ++a) {
    const Action action = static_cast<Action>(a);
    for (uint32_t seed = 0; seed < 30; ++seed) {
      CaptionFacts facts;
      facts.action = action;
      facts.variation = SampleVariation(action, seed);
      const std::vector<std::string> c = GenerateCaptions(facts, seed, 4);
      ASSERT_GE(c.size(), 3u) << ActionName(action);
      EXPECT_EQ(std::set<std::string>(c.begin(), c.end()).size(), c.size());
      for (const std::string& s : c) {
        EXPECT_TRUE(MentionsAction(s, action)) << ActionName(action) << ": " << s;
      }
      EXPECT_EQ(c, GenerateCaptions(facts, seed, 4));
    }
  }
}

TEST(Captions, TurnDirectionMatches) {
  for (Action action : {Action::kWalk, Action::kRun, Action::kCrawl}) {
    for (float turn : {1.2f, -1.2f, 6.0f, -6.0f}) {
      CaptionFacts facts;
      facts.action = action;
      facts.variation.turn = turn;
      const std::string want = turn > 0 ? "left" : "right";
      const std::string other = turn > 0 ? "right" : "left";
      for (uint32_t seed = 0; seed < 10; ++seed) {
        for (const std::string& s : GenerateCaptions(facts, seed, 4)) {
          EXPECT_TRUE(absl::StrContains(s, want)) << s;
          EXPECT_FALSE(absl::StrContains(s, other)) << s;
          if (std::abs(turn) > 4) EXPECT_TRUE(absl::StrContains(s, "circle")) << s;
        }
      }
    }
  }
  CaptionFacts straight;
  for (const std::string& s : GenerateCaptions(straight, 1, 4)) {
    EXPECT_FALSE(absl::StrContains(s, "left") || absl::StrContains(s, "right")) << s;
  }
}

TEST(Captions, HandednessMatches) {
  for (Action action : {Action::kThrow, Action::kKick, Action::kWave}) {
    for (Side side : {Side::kLeft, Side::kRight}) {
      CaptionFacts facts;
      facts.action = action;
      facts.variation.side = side;
      const std::string want = side == Side::kLeft ? "left" : "right";
      const std::string other = side == Side::kLeft ? "right" : "left";
      for (uint32_t seed = 0; seed < 10; ++seed) {
        for (const std::string& s : GenerateCaptions(facts, seed, 4)) {
          EXPECT_TRUE(absl::StrContains(s, want)) << s;
          EXPECT_FALSE(absl::StrContains(s, other)) << s;
        }
      }
    }
  }
}

TEST(Captions, SubjectNounFollowsSexAndRepetitionsAreCounted) {
  CaptionFacts facts;
  facts.action = Action::kJump;
  facts.variation.repetitions = 2;
  facts.has_sex = true;
  facts.sex = 1.2f;
  bool woman = false, twice = false;
  for (uint32_t seed = 0; seed < 20; ++seed) {
    for (const std::string& s : GenerateCaptions(facts, seed, 4)) {
      EXPECT_FALSE(absl::StrContains(s, " man") || absl::StartsWith(s, "a man")) << s;
      woman |= absl::StrContains(s, "woman");
      twice |= absl::StrContains(s, "twice");
    }
  }
  EXPECT_TRUE(woman);
  EXPECT_TRUE(twice);
}

// For clips whose variation is unknown (real capture): the action's verb and nothing a
// clip of it could contradict -- no side, count, pace, path or sex.
TEST(Captions, ActionOnlyCaptionsNameTheActionAndNothingElse) {
  for (int a = 0; a < kNumActions; ++a) {
    const Action action = static_cast<Action>(a);
    const std::vector<std::string> c = GenerateActionCaptions(action, 5, 3);
    EXPECT_EQ(c, GenerateActionCaptions(action, 5, 3));
    EXPECT_EQ(c.size(), 3u);
    EXPECT_EQ(std::set<std::string>(c.begin(), c.end()).size(), c.size());
    EXPECT_EQ(GenerateActionCaptions(action, 5, 100).size(), 12u);
    for (const std::string& s : GenerateActionCaptions(action, 9, 12)) {
      bool verb = false;
      for (const std::string& stem : ActionVerbStems(action)) verb |= absl::StrContains(s, stem);
      EXPECT_TRUE(verb) << s;
      for (const char* word : {"left", "right", "once", "twice", "times", "slowly", "quickly",
                               "forward", "circle", "woman", " man", "her ", "his "}) {
        EXPECT_FALSE(absl::StrContains(s, word)) << s;
      }
    }
  }
}

}  // namespace
}  // namespace smd
