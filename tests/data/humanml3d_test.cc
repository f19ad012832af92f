#include "core/data/humanml3d.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace smd {
namespace {

using ::testing::HasSubstr;

TEST(HumanMl3d, ParsesCaptionLines) {
  absl::StatusOr<std::vector<HumanMl3dCaption>> c = ParseHumanMl3dText(
      "a man walks forward.#a/DET man/NOUN walk/VERB forward/ADV#0.0#0.0\r\n"
      "\n"
      "a person jumps #1 then waits.#a/DET person/NOUN jump/VERB#1.5#3.25\n"
      "someone turns.#someone/PRON turn/VERB#nan#nan\n",
      "000021.txt");
  ASSERT_TRUE(c.ok()) << c.status();
  ASSERT_EQ(c->size(), 3u);
  EXPECT_EQ((*c)[0].caption, "a man walks forward.");
  EXPECT_EQ((*c)[0].tokens.size(), 4u);
  EXPECT_EQ((*c)[0].tokens[1], "man/NOUN");
  EXPECT_TRUE((*c)[0].whole_clip());
  EXPECT_EQ((*c)[1].caption, "a person jumps #1 then waits.");
  EXPECT_DOUBLE_EQ((*c)[1].start_seconds, 1.5);
  EXPECT_DOUBLE_EQ((*c)[1].end_seconds, 3.25);
  EXPECT_FALSE((*c)[1].whole_clip());
  EXPECT_TRUE((*c)[2].whole_clip());  // nan means the whole clip
}

TEST(HumanMl3d, MalformedLinesNameFileAndLine) {
  EXPECT_THAT(ParseHumanMl3dText("ok#a/DET#0#0\nbroken line\n", "t.txt").status().message(),
              HasSubstr("t.txt:2: expected caption#tokens#start#end"));
  EXPECT_THAT(ParseHumanMl3dText("#a/DET#0#0\n", "t.txt").status().message(),
              HasSubstr("t.txt:1: empty caption"));
  EXPECT_THAT(ParseHumanMl3dText("x#a/DET#zero#0\n", "t.txt").status().message(),
              HasSubstr("t.txt:1: start time 'zero' is not a number"));
  EXPECT_THAT(ParseHumanMl3dText("x#a/DET#-1#0\n", "t.txt").status().message(),
              HasSubstr("t.txt:1: start time"));
  EXPECT_THAT(ParseHumanMl3dText("x#a/DET#3#2\n", "t.txt").status().message(),
              HasSubstr("t.txt:1: end 2 s is before start 3 s"));
  EXPECT_THAT(ParseHumanMl3dText("\n\n", "t.txt").status().message(), HasSubstr("no captions"));
  EXPECT_EQ(ReadHumanMl3dText("/nonexistent/t.txt").status().code(), absl::StatusCode::kNotFound);
}

TEST(HumanMl3d, ParsesSplitLists) {
  absl::StatusOr<std::vector<std::string>> ids =
      ParseSplitList("000000\n 000001 \r\n\nM000002\n", "train.txt");
  ASSERT_TRUE(ids.ok()) << ids.status();
  EXPECT_EQ(*ids, (std::vector<std::string>{"000000", "000001", "M000002"}));
  EXPECT_THAT(ParseSplitList("a\nb c\n", "train.txt").status().message(),
              HasSubstr("train.txt:2: id 'b c' contains whitespace"));
  EXPECT_THAT(ParseSplitList("a\nb\na\n", "train.txt").status().message(),
              HasSubstr("train.txt:3: id 'a' is listed twice"));
}

}  // namespace
}  // namespace smd
