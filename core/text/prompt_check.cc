#include "core/text/prompt_check.h"

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"

namespace smd {

std::string QuotedWords(const std::vector<std::string>& words) {
  std::string out;
  for (const std::string& w : words) absl::StrAppend(&out, out.empty() ? "" : ", ", "\"", w, "\"");
  return out;
}

absl::StatusOr<std::vector<std::string>> PromptWarnings(const MappedPrompt& mapped, size_t vocabulary_words) {
  if (mapped.known_words == 0) {
    return absl::InvalidArgumentError(absl::StrCat("no word is known to the model or maps onto one through WordNet: ",
                                                   mapped.unmapped.empty() ? "it has only grammar words" : QuotedWords(mapped.unmapped), " (it knows the ", vocabulary_words,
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
