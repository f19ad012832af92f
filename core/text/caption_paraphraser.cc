#include "core/text/caption_paraphraser.h"

#include <algorithm>
#include <cctype>
#include <random>
#include <set>
#include <unordered_set>

#include "absl/strings/str_join.h"
#include "core/data/split.h"
#include "core/model/text_vocabulary.h"
#include "core/text/inflection.h"
#include "core/text/prompt_mapper.h"

namespace smd {
namespace {

// Words whose synonyms would change what the caption says about the motion: its sides,
// directions and counts ("left" has the synonym "remaining", "up" "awake").
bool IsFactWord(const std::string& word) {
  static const auto* words = new std::unordered_set<std::string>{
      "left", "right", "forward", "forwards", "backward", "backwards", "back", "ahead", "up", "down", "around",
      "once", "twice", "times", "both", "zero", "two", "three", "four", "five", "six", "seven", "eight", "nine",
      "ten", "straight", "circle", "place", "then", "again"};
  return words->count(word) > 0 || std::isdigit(static_cast<unsigned char>(word[0]));
}

}  // namespace

std::vector<std::string> CaptionParaphraser::AlternativesOf(const std::string& word) const {
  {
    std::lock_guard<std::mutex> hold(mu_);
    if (auto it = cache_.find(word); it != cache_.end()) return it->second;
  }
  std::vector<std::string> out;
  if (!word.empty() && !IsFactWord(word) && !PromptMapper::IsFunctionWord(word)) {
    for (const std::string& lemma : wordnet_->BaseForms(word)) {
      const Inflection how = InflectionOf(word, lemma);
      if (how == Inflection::kOther) continue;  // irregular: its alternatives' forms are unknown
      for (const std::string& alternative : wordnet_->Alternatives(lemma, kSenses)) {
        std::string inflected = Inflect(alternative, how);
        if (inflected != word && std::find(out.begin(), out.end(), inflected) == out.end()) {
          out.push_back(std::move(inflected));
        }
      }
      if (!out.empty()) break;
    }
  }
  std::lock_guard<std::mutex> hold(mu_);
  cache_.emplace(word, out);
  return out;
}

std::vector<std::string> CaptionParaphraser::Paraphrase(absl::string_view caption, uint64_t seed, int count) const {
  const std::vector<std::string> tokens = TokenizeCaption(caption);
  std::vector<size_t> replaceable;
  std::vector<std::vector<std::string>> alternatives(tokens.size());
  for (size_t i = 0; i < tokens.size(); ++i) {
    alternatives[i] = AlternativesOf(tokens[i]);
    if (!alternatives[i].empty()) replaceable.push_back(i);
  }
  std::vector<std::string> out;
  if (replaceable.empty() || count <= 0) return out;
  // The caption's own hash in the seed: each caption gets its own draws.
  std::mt19937_64 rng(seed ^ SubjectHash(caption));
  const std::string original = absl::StrJoin(tokens, " ");
  std::set<std::string> seen{original};
  for (int attempt = 0; attempt < 8 * count && static_cast<int>(out.size()) < count; ++attempt) {
    std::vector<std::string> words = tokens;
    const int replace = replaceable.size() > 1 && rng() % 3 == 0 ? 2 : 1;
    std::vector<size_t> positions = replaceable;
    for (int r = 0; r < replace; ++r) {
      const size_t pick = r + rng() % (positions.size() - r);
      std::swap(positions[r], positions[pick]);
      const std::vector<std::string>& options = alternatives[positions[r]];
      words[positions[r]] = options[rng() % options.size()];
    }
    std::string text = absl::StrJoin(words, " ");
    if (seen.insert(text).second) out.push_back(std::move(text));
  }
  return out;
}

}  // namespace smd
