#include "core/text/prompt_check.h"

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"

namespace smd {

std::string QuotedWords(const std::vector<std::string>& words) {
  std::string out;
  for (const std::string& w : words) absl::StrAppend(&out, out.empty() ? "" : ", ", "\"", w, "\"");
  return out;
}

absl::StatusOr<std::vector<std::string>> PromptWarnings(const MappedPrompt& mapped, size_t vocabulary_words) {
  // Grammar words are in the vocabulary too ("a", "the"), but a prompt of nothing else
  // gives the model nothing to follow: its motion would be the unconditional one.
  bool content = false;
  for (absl::string_view w : absl::StrSplit(mapped.text, ' ', absl::SkipEmpty())) {
    content = content || !PromptMapper::IsFunctionWord(w);
  }
  if (mapped.known_words > 0 && !content) {
    return absl::InvalidArgumentError(
        absl::StrCat("has only grammar words (\"", mapped.text, "\"): nothing for the model to follow"));
  }
  if (mapped.known_words == 0) {
    const std::string words = mapped.unmapped.empty() ? "it has only grammar words" : QuotedWords(mapped.unmapped);
    return absl::InvalidArgumentError(absl::StrCat("no word is known to the model or maps onto one through WordNet: ",
                                                   words, " (it knows the ", vocabulary_words,
                                                   " words of its training captions)"));
  }
  std::vector<std::string> warnings;
  if (!mapped.mapped.empty()) {
    warnings.push_back(absl::StrCat("words mapped through WordNet: ", PromptMapper::DescribeMappings(mapped.mapped)));
  }
  if (!mapped.unmapped.empty()) {
    warnings.push_back(absl::StrCat("words unknown to the model carry no meaning: ", QuotedWords(mapped.unmapped)));
  }
  return warnings;
}

}  // namespace smd
