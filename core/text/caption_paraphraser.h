// Paraphrases of training captions through WordNet (core/text/wordnet.h), so that a text
// encoder trained on a small caption grammar also learns the words users type: words are
// replaced by synonyms and more specific words of their most frequent senses, inflected
// as the original ("a person walks forward" -> "a person saunters forward", "someone
// marches forward"). Words that carry the caption's facts (sides, directions, counts) and
// grammar words are kept.
//
//   CaptionParaphraser paraphraser(wordnet);
//   std::vector<std::string> p = paraphraser.Paraphrase("a man kicks with his left leg", 7, 2);
//
// Thread-safe; deterministic per (caption, seed).
#ifndef SMD_CORE_TEXT_CAPTION_PARAPHRASER_H_
#define SMD_CORE_TEXT_CAPTION_PARAPHRASER_H_

#include <cstdint>
#include <mutex>
#include <string>
#include <unordered_map>
#include <vector>

#include "absl/strings/string_view.h"
#include "core/text/wordnet.h"

namespace smd {

class CaptionParaphraser {
 public:
  // How many of a word's WordNet senses lend it alternatives: the first two cover the
  // captions' meanings ("walk": to go on foot; "throw": to propel through the air).
  static constexpr int kSenses = 2;

  // `wordnet` must outlive the paraphraser.
  explicit CaptionParaphraser(const WordNet* wordnet) : wordnet_(wordnet) {}

  // Up to `count` distinct paraphrases, each with one or two words replaced, as the
  // caption's tokens (core/model/text_vocabulary.h TokenizeCaption) joined by spaces.
  // Fewer (or none) if WordNet has no alternatives for the caption's words.
  std::vector<std::string> Paraphrase(absl::string_view caption, uint64_t seed, int count) const;

  // The words that can replace `word` in place (inflected like it); empty for kept words.
  std::vector<std::string> AlternativesOf(const std::string& word) const;

 private:
  const WordNet* wordnet_;
  mutable std::mutex mu_;
  mutable std::unordered_map<std::string, std::vector<std::string>> cache_;  // guarded by mu_
};

}  // namespace smd

#endif  // SMD_CORE_TEXT_CAPTION_PARAPHRASER_H_
