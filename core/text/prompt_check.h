// What smd tells a user about a prompt before generating from it, worded once for every
// entry point (the server's request check, `smd generate`): the words WordNet mapped, the
// words that still mean nothing to the model, or a refusal when no word means anything.
//
//   MappedPrompt mapped = mapper.Map(text);
//   absl::StatusOr<std::vector<std::string>> warnings =
//       PromptWarnings(mapped, bundle.vocabulary.words().size());
//   // warnings: {"words mapped through WordNet: \"saunters\" -> \"walks\" (hypernym)"}
//
// A prompt with no known word is refused rather than served: the motion would ignore it.
#ifndef SMD_CORE_TEXT_PROMPT_CHECK_H_
#define SMD_CORE_TEXT_PROMPT_CHECK_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/text/prompt_mapper.h"

namespace smd {

// Warnings without a field name (callers prefix "text: " or "--text: "), in this order:
// mapped words, then words unknown to the model. INVALID_ARGUMENT naming the unmapped
// words and the vocabulary's size when `mapped` has no known word, and when its only
// known words are grammar words ("the a").
absl::StatusOr<std::vector<std::string>> PromptWarnings(const MappedPrompt& mapped, size_t vocabulary_words);

// "\"a\", \"b\"": words quoted for a message.
std::string QuotedWords(const std::vector<std::string>& words);

}  // namespace smd

#endif  // SMD_CORE_TEXT_PROMPT_CHECK_H_
