// What smd tells a user about a prompt before generating from it, worded and decided once
// for every entry point (the server's request check, `smd generate`): the words WordNet
// mapped, the words that still mean nothing to the model, the words past what the text
// encoder reads, or a refusal when no word means anything.
//
//   absl::StatusOr<std::vector<std::string>> warnings =
//       CheckPrompt(text, *bundle.prompt_mapper, bundle.vocabulary.words().size(),
//                   bundle.config.text_max_tokens);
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
// mapped words, then words unknown to the model. INVALID_ARGUMENT when `mapped` has no
// words, only grammar words ("the a", known or not), or no known word (naming the
// unmapped words and the vocabulary's size).
absl::StatusOr<std::vector<std::string>> PromptWarnings(const MappedPrompt& mapped, size_t vocabulary_words);

// The prompt as a text encoder that reads its first `max_tokens` words sees it: those
// words mapped by `mapper` and judged by PromptWarnings, then a warning when words past
// them are not read.
absl::StatusOr<std::vector<std::string>> CheckPrompt(absl::string_view text, const PromptMapper& mapper,
                                                     size_t vocabulary_words, int max_tokens);

// "\"a\", \"b\"": words quoted for a message.
std::string QuotedWords(const std::vector<std::string>& words);

}  // namespace smd

#endif  // SMD_CORE_TEXT_PROMPT_CHECK_H_
