// The word vocabulary of smd's trained text encoder, built from the training captions.
// Tokenisation is deliberately simple and stable: lower-case, split on anything that is
// not a letter, digit or apostrophe. Id 0 pads, id 1 stands for any unknown word, so a
// prompt with words the model never saw still encodes (those words just carry no meaning).
//
//   TextVocabulary vocab = TextVocabulary::Build(all_captions, /*min_count=*/1);
//   std::vector<int64_t> ids = vocab.Encode("A person walks forward", 32);
#ifndef SMD_CORE_MODEL_TEXT_VOCABULARY_H_
#define SMD_CORE_MODEL_TEXT_VOCABULARY_H_

#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace smd {

std::vector<std::string> TokenizeCaption(absl::string_view text);

class TextVocabulary {
 public:
  static constexpr int64_t kPad = 0;
  static constexpr int64_t kUnknown = 1;

  // Words seen at least `min_count` times, sorted by descending count then
  // alphabetically, so the same captions always give the same ids.
  static TextVocabulary Build(const std::vector<std::string>& captions, int min_count = 1);
  // From words in id order (ids 0 and 1 are implicit). INVALID_ARGUMENT on an empty or
  // duplicate word.
  static absl::StatusOr<TextVocabulary> FromWords(std::vector<std::string> words);

  int64_t size() const { return static_cast<int64_t>(words_.size()) + 2; }
  const std::vector<std::string>& words() const { return words_; }  // ids 2, 3, ...

  // Token ids, truncated to `max_tokens` (at least 1: an empty text encodes as unknown).
  std::vector<int64_t> Encode(absl::string_view text, int max_tokens) const;
  // How many of the text's words are unknown (for warnings at the API boundary).
  int CountUnknown(absl::string_view text) const;

 private:
  std::vector<std::string> words_;
  std::unordered_map<std::string, int64_t> ids_;
};

}  // namespace smd

#endif  // SMD_CORE_MODEL_TEXT_VOCABULARY_H_
