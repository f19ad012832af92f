#include "core/text/prompt_check.h"

#include <gtest/gtest.h>

namespace smd {
namespace {

// The warnings say what was mapped, then what still means nothing; a prompt that means
// nothing at all is refused, naming its words and the vocabulary's size.
TEST(PromptWarnings, MappedThenUnknownWordsAndARefusalWhenNothingIsKnown) {
  MappedPrompt m;
  m.text = "a woman walks zorbly";
  m.mapped = {{"saunters", "walks", "hypernym"}};
  m.unmapped = {"zorbly"};
  m.known_words = 2;
  absl::StatusOr<std::vector<std::string>> w = PromptWarnings(m, 120);
  ASSERT_TRUE(w.ok()) << w.status();
  ASSERT_EQ(w->size(), 2u);
  EXPECT_EQ((*w)[0], "words mapped through WordNet: \"saunters\" -> \"walks\" (hypernym)");
  EXPECT_EQ((*w)[1], "words unknown to the model carry no meaning: \"zorbly\"");

  MappedPrompt known;
  known.text = "a person walks";
  known.known_words = 3;
  EXPECT_TRUE(PromptWarnings(known, 120)->empty());

  MappedPrompt grammar_only;  // known words, but none the model could follow
  grammar_only.text = "the a";
  grammar_only.known_words = 2;
  absl::StatusOr<std::vector<std::string>> empty_prompt = PromptWarnings(grammar_only, 120);
  EXPECT_EQ(empty_prompt.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(empty_prompt.status().message(), "has only grammar words (\"the a\"): nothing for the model to follow");

  MappedPrompt nothing;
  nothing.text = "zorbly quux";
  nothing.unmapped = {"zorbly", "quux"};
  absl::StatusOr<std::vector<std::string>> refused = PromptWarnings(nothing, 120);
  EXPECT_EQ(refused.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(refused.status().message(),
            "no word is known to the model or maps onto one through WordNet: \"zorbly\", \"quux\" (it knows the 120 "
            "words of its training captions)");
  MappedPrompt grammar;  // grammar words the vocabulary lacks: refused as the known ones are
  grammar.text = "the a";
  EXPECT_EQ(PromptWarnings(grammar, 120).status().message(),
            "has only grammar words (\"the a\"): nothing for the model to follow");
  EXPECT_EQ(PromptWarnings(MappedPrompt{}, 120).status().message(), "has no words");
}

// Only the words the text encoder reads are judged, and the rest are named in a warning.
TEST(CheckPrompt, JudgesTheWordsTheEncoderReads) {
  const TextVocabulary vocabulary = TextVocabulary::Build({"a person walks forward"});
  const PromptMapper mapper(vocabulary, nullptr);
  absl::StatusOr<std::vector<std::string>> w = CheckPrompt("a person walks zorbly", mapper, 4, 3);
  ASSERT_TRUE(w.ok()) << w.status();
  EXPECT_EQ(*w, (std::vector<std::string>{"only the first 3 of its 4 words are read"}));
  // Its one content word is past what is read: nothing for the model to follow.
  EXPECT_FALSE(CheckPrompt("the a walks", mapper, 4, 2).ok());
  EXPECT_TRUE(CheckPrompt("the a walks", mapper, 4, 3).ok());
  absl::StatusOr<std::vector<std::string>> unknown = CheckPrompt("zorbly walks", mapper, 4, 32);
  ASSERT_TRUE(unknown.ok()) << unknown.status();
  EXPECT_EQ(*unknown, (std::vector<std::string>{"words unknown to the model carry no meaning: \"zorbly\""}));
}

}  // namespace
}  // namespace smd
