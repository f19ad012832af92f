#include "core/text/inflection.h"

#include <gtest/gtest.h>

namespace smd {
namespace {

TEST(Inflection, RegularRules) {
  EXPECT_EQ(Inflect("saunter", Inflection::kThirdPerson), "saunters");
  EXPECT_EQ(Inflect("push", Inflection::kThirdPerson), "pushes");
  EXPECT_EQ(Inflect("carry", Inflection::kThirdPerson), "carries");
  EXPECT_EQ(Inflect("play", Inflection::kThirdPerson), "plays");
  EXPECT_EQ(Inflect("jog", Inflection::kGerund), "jogging");
  EXPECT_EQ(Inflect("wave", Inflection::kGerund), "waving");
  EXPECT_EQ(Inflect("tie", Inflection::kGerund), "tying");
  EXPECT_EQ(Inflect("see", Inflection::kGerund), "seeing");
  EXPECT_EQ(Inflect("box", Inflection::kGerund), "boxing");
  EXPECT_EQ(Inflect("wander", Inflection::kGerund), "wandering");
  EXPECT_EQ(Inflect("hop", Inflection::kPast), "hopped");
  EXPECT_EQ(Inflect("hike", Inflection::kPast), "hiked");
  EXPECT_EQ(Inflect("hurry", Inflection::kPast), "hurried");
  EXPECT_EQ(Inflect("walk", Inflection::kNone), "walk");
  EXPECT_EQ(Inflect("echo", Inflection::kThirdPerson), "echoes");
}

// Irregular verbs: the regular rules gave "gos" and "haves", which paraphrases then taught
// the model of 21 Dec 2026 as words.
TEST(Inflection, IrregularVerbs) {
  EXPECT_EQ(Inflect("go", Inflection::kThirdPerson), "goes");
  EXPECT_EQ(Inflect("have", Inflection::kThirdPerson), "has");
  EXPECT_EQ(Inflect("do", Inflection::kThirdPerson), "does");
  EXPECT_EQ(Inflect("be", Inflection::kThirdPerson), "is");
  EXPECT_EQ(Inflect("run", Inflection::kPast), "ran");
  EXPECT_EQ(Inflect("sit", Inflection::kPast), "sat");
  EXPECT_EQ(Inflect("go", Inflection::kGerund), "going");
  EXPECT_EQ(InflectionOf("threw", "throw"), Inflection::kPast);
}

TEST(Inflection, OfAWordAgainstItsLemma) {
  EXPECT_EQ(InflectionOf("walks", "walk"), Inflection::kThirdPerson);
  EXPECT_EQ(InflectionOf("jogging", "jog"), Inflection::kGerund);
  EXPECT_EQ(InflectionOf("waved", "wave"), Inflection::kPast);
  EXPECT_EQ(InflectionOf("walk", "walk"), Inflection::kNone);
  EXPECT_EQ(InflectionOf("ran", "run"), Inflection::kPast);    // irregular, in the table
  EXPECT_EQ(InflectionOf("swam", "swim"), Inflection::kOther);  // irregular, not in it
  EXPECT_EQ(InflectionOf("arms", "arm"), Inflection::kThirdPerson);  // a plural looks the same
}

}  // namespace
}  // namespace smd
