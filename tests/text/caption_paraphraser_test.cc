#include "core/text/caption_paraphraser.h"

#include <algorithm>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "absl/strings/str_split.h"
#include "tests/testing/wordnet.h"

namespace smd {
namespace {

std::vector<std::string> Words(const std::string& s) { return absl::StrSplit(s, ' '); }

TEST(CaptionParaphraser, ReplacesOneOrTwoWordsKeepingFactsAndGrammar) {
  SMD_WORDNET_OR_SKIP(wordnet);
  CaptionParaphraser paraphraser(wordnet);
  const std::string caption = "a man kicks with his left leg, then walks forward";
  const std::vector<std::string> original = Words("a man kicks with his left leg then walks forward");
  const std::vector<std::string> p = paraphraser.Paraphrase(caption, 7, 6);
  ASSERT_GE(p.size(), 3u);
  for (const std::string& text : p) {
    const std::vector<std::string> words = Words(text);
    ASSERT_EQ(words.size(), original.size()) << text;
    int changed = 0;
    for (size_t i = 0; i < words.size(); ++i) {
      if (words[i] == original[i]) continue;
      ++changed;
      // Neither a side, a direction nor a grammar word is ever replaced.
      for (const char* kept : {"a", "with", "his", "left", "then", "forward"}) EXPECT_NE(original[i], kept) << text;
    }
    EXPECT_GE(changed, 1) << text;
    EXPECT_LE(changed, 2) << text;
  }
  EXPECT_EQ(std::set<std::string>(p.begin(), p.end()).size(), p.size());  // distinct
  EXPECT_EQ(paraphraser.Paraphrase(caption, 7, 6), p);                   // deterministic
  EXPECT_NE(paraphraser.Paraphrase(caption, 8, 6), p);                   // the seed matters
}

TEST(CaptionParaphraser, AlternativesAreInflectedLikeTheWordAndMoreSpecificOnesAreAmongThem) {
  SMD_WORDNET_OR_SKIP(wordnet);
  CaptionParaphraser paraphraser(wordnet);
  const std::vector<std::string> walks = paraphraser.AlternativesOf("walks");
  EXPECT_NE(std::find(walks.begin(), walks.end(), "saunters"), walks.end());  // a hyponym of walk
  EXPECT_NE(std::find(walks.begin(), walks.end(), "marches"), walks.end());
  for (const std::string& w : walks) EXPECT_EQ(w.back(), 's') << w;
  const std::vector<std::string> throwing = paraphraser.AlternativesOf("throwing");
  ASSERT_FALSE(throwing.empty());
  for (const std::string& w : throwing) EXPECT_EQ(w.substr(w.size() - 3), "ing") << w;
  EXPECT_TRUE(paraphraser.AlternativesOf("left").empty());
  EXPECT_TRUE(paraphraser.AlternativesOf("the").empty());
  EXPECT_TRUE(paraphraser.AlternativesOf("swam").empty());  // irregular and not in the table: left alone
  EXPECT_TRUE(paraphraser.Paraphrase("xqzvv the left", 1, 3).empty());
}

}  // namespace
}  // namespace smd
