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
  nothing.unmapped = {"zorbly", "quux"};
  absl::StatusOr<std::vector<std::string>> refused = PromptWarnings(nothing, 120);
  EXPECT_EQ(refused.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(refused.status().message(),
            "no word is known to the model or maps onto one through WordNet: \"zorbly\", \"quux\" (it knows the 120 "
            "words of its training captions)");
  MappedPrompt grammar;  // "the a": nothing unknown either
  EXPECT_NE(PromptWarnings(grammar, 120).status().message().find("it has only grammar words"), std::string::npos);
}

}  // namespace
}  // namespace smd
