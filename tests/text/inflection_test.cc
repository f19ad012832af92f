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
}

TEST(Inflection, OfAWordAgainstItsLemma) {
  EXPECT_EQ(InflectionOf("walks", "walk"), Inflection::kThirdPerson);
  EXPECT_EQ(InflectionOf("jogging", "jog"), Inflection::kGerund);
  EXPECT_EQ(InflectionOf("waved", "wave"), Inflection::kPast);
  EXPECT_EQ(InflectionOf("walk", "walk"), Inflection::kNone);
  EXPECT_EQ(InflectionOf("ran", "run"), Inflection::kOther);  // irregular
  EXPECT_EQ(InflectionOf("arms", "arm"), Inflection::kThirdPerson);  // a plural looks the same
}

}  // namespace
}  // namespace smd
