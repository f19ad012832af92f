#include "core/text/prompt_mapper.h"

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/testing/wordnet.h"

namespace smd {
namespace {

// A vocabulary like a procedural model's: "walks" more often than "walking".
TextVocabulary Vocabulary() {
  return TextVocabulary::Build({"a person walks forward", "a person walks", "someone walking", "a man runs",
                                "a woman jumps up", "a person throws a ball", "the person sits down"});
}

TEST(PromptMapper, KnownWordsStayAndUnknownOnesMapOntoTheirNearestKnownWord) {
  SMD_WORDNET_OR_SKIP(wordnet);
  PromptMapper mapper(Vocabulary(), wordnet);
  const MappedPrompt m = mapper.Map("A woman saunters forward");
  EXPECT_EQ(m.text, "a woman walks forward");
  ASSERT_EQ(m.mapped.size(), 1u);
  EXPECT_EQ(m.mapped[0].word, "saunters");
  EXPECT_EQ(m.mapped[0].known, "walks");  // the captions' most used form of "walk"
  EXPECT_TRUE(m.unmapped.empty());
  EXPECT_EQ(m.known_words, 4);

  EXPECT_EQ(mapper.Map("he sprints").mapped.at(0).known, "runs");
  EXPECT_EQ(mapper.Map("someone tosses a ball").mapped.at(0).known, "throws");
  EXPECT_EQ(mapper.Map("jumped").mapped.at(0).relation, "base form");
}

TEST(PromptMapper, GrammarWordsAreNeverMappedAndNonsenseStaysUnknown) {
  SMD_WORDNET_OR_SKIP(wordnet);
  PromptMapper mapper(Vocabulary(), wordnet);
  // "he" is helium and "it" information technology to WordNet; neither means a motion.
  const MappedPrompt m = mapper.Map("he it xqzvv xqzvv");
  EXPECT_TRUE(m.mapped.empty());
  EXPECT_EQ(m.unmapped, (std::vector<std::string>{"xqzvv"}));  // distinct, grammar words not listed
  EXPECT_EQ(m.known_words, 0);
  EXPECT_EQ(m.text, "he it xqzvv xqzvv");
  EXPECT_TRUE(PromptMapper::IsFunctionWord("the"));
  EXPECT_FALSE(PromptMapper::IsFunctionWord("walks"));
}

// A mapper made from another's index (what a model bundle stores) maps as the one that
// built it, without WordNet look-ups of its own vocabulary.
TEST(PromptMapper, AStoredIndexMapsAsTheOneThatBuiltIt) {
  SMD_WORDNET_OR_SKIP(wordnet);
  const PromptMapper built(Vocabulary(), wordnet);
  ASSERT_FALSE(built.lemma_index().empty());
  EXPECT_EQ(built.lemma_index().at("walk/verb"), "walks");
  const PromptMapper stored(Vocabulary(), wordnet, built.lemma_index());
  EXPECT_EQ(stored.lemma_index(), built.lemma_index());
  for (const char* prompt : {"A woman saunters forward", "he sprints", "someone tosses a ball", "jumped",
                             "he it xqzvv", "a runner hops"}) {
    const MappedPrompt a = built.Map(prompt);
    const MappedPrompt b = stored.Map(prompt);
    EXPECT_EQ(a.text, b.text) << prompt;
    EXPECT_EQ(PromptMapper::DescribeMappings(a.mapped), PromptMapper::DescribeMappings(b.mapped)) << prompt;
    EXPECT_EQ(a.unmapped, b.unmapped) << prompt;
    EXPECT_EQ(a.known_words, b.known_words) << prompt;
  }
}

TEST(PromptMapper, WithoutWordNetNothingIsMapped) {
  PromptMapper mapper(Vocabulary(), nullptr);
  const MappedPrompt m = mapper.Map("a woman saunters");
  EXPECT_TRUE(m.mapped.empty());
  EXPECT_EQ(m.unmapped, (std::vector<std::string>{"saunters"}));
  EXPECT_EQ(m.known_words, 2);
}

TEST(PromptMapper, TheSameWordMapsOnceAndTheMappingReadsAsAWarning) {
  SMD_WORDNET_OR_SKIP(wordnet);
  PromptMapper mapper(Vocabulary(), wordnet);
  const MappedPrompt m = mapper.Map("saunters and saunters");
  EXPECT_EQ(m.text, "walks and walks");
  ASSERT_EQ(m.mapped.size(), 1u);
  EXPECT_EQ(PromptMapper::DescribeMappings(m.mapped), "\"saunters\" -> \"walks\" (" + m.mapped[0].relation + ")");
  EXPECT_EQ(mapper.Map("saunters and saunters").text, m.text);  // deterministic
}

}  // namespace
}  // namespace smd
