#include "core/text/prompt_check.h"

#include <algorithm>
#include <cstddef>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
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
  if (mapped.text.empty()) return absl::InvalidArgumentError("has no words");
  bool content = false;
  for (absl::string_view w : absl::StrSplit(mapped.text, ' ', absl::SkipEmpty())) {
    content = content || !PromptMapper::IsFunctionWord(w);
  }
  if (!content) {
    return absl::InvalidArgumentError(
        absl::StrCat("has only grammar words (\"", mapped.text, "\"): nothing for the model to follow"));
  }
  if (mapped.known_words == 0) {
    return absl::InvalidArgumentError(absl::StrCat("no word is known to the model or maps onto one through WordNet: ",
                                                   QuotedWords(mapped.unmapped), " (it knows the ", vocabulary_words,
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

absl::StatusOr<std::vector<std::string>> CheckPrompt(absl::string_view text, const PromptMapper& mapper,
                                                     size_t vocabulary_words, int max_tokens) {
  const std::vector<std::string> words = TokenizeCaption(text);
  const size_t read = std::min<size_t>(words.size(), static_cast<size_t>(std::max(max_tokens, 0)));
  absl::StatusOr<std::vector<std::string>> warnings = PromptWarnings(
      mapper.Map(absl::StrJoin(words.begin(), words.begin() + static_cast<std::ptrdiff_t>(read), " ")),
      vocabulary_words);
  if (warnings.ok() && read < words.size()) {
    warnings->push_back(absl::StrCat("only the first ", read, " of its ", words.size(), " words are read"));
  }
  return warnings;
}

}  // namespace smd
