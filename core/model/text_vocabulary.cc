#include "core/model/text_vocabulary.h"

#include <algorithm>
#include <cctype>
#include <map>

#include "absl/strings/str_cat.h"

namespace smd {

std::vector<std::string> TokenizeCaption(absl::string_view text) {
  std::vector<std::string> tokens;
  std::string current;
  for (char ch : text) {
    const unsigned char c = static_cast<unsigned char>(ch);
    if (std::isalnum(c) || c == '\'') {
      current.push_back(static_cast<char>(std::tolower(c)));
    } else if (!current.empty()) {
      tokens.push_back(std::move(current));
      current.clear();
    }
  }
  if (!current.empty()) tokens.push_back(std::move(current));
  return tokens;
}

TextVocabulary TextVocabulary::Build(const std::vector<std::string>& captions, int min_count) {
  std::map<std::string, int> counts;
  for (const std::string& caption : captions) {
    for (std::string& token : TokenizeCaption(caption)) ++counts[token];
  }
  std::vector<std::pair<std::string, int>> sorted(counts.begin(), counts.end());
  std::stable_sort(sorted.begin(), sorted.end(),
                   [](const auto& a, const auto& b) { return a.second > b.second; });
  std::vector<std::string> words;
  for (auto& [word, count] : sorted) {
    if (count >= min_count) words.push_back(word);
  }
  return *FromWords(std::move(words));
}

absl::StatusOr<TextVocabulary> TextVocabulary::FromWords(std::vector<std::string> words) {
  TextVocabulary vocab;
  for (size_t i = 0; i < words.size(); ++i) {
    if (words[i].empty()) return absl::InvalidArgumentError("vocabulary: empty word");
    if (!vocab.ids_.emplace(words[i], static_cast<int64_t>(i) + 2).second) {
      return absl::InvalidArgumentError(absl::StrCat("vocabulary: duplicate word \"", words[i], "\""));
    }
  }
  vocab.words_ = std::move(words);
  return vocab;
}

std::vector<int64_t> TextVocabulary::Encode(absl::string_view text, int max_tokens) const {
  std::vector<int64_t> ids;
  for (const std::string& token : TokenizeCaption(text)) {
    if (static_cast<int>(ids.size()) >= max_tokens) break;
    auto it = ids_.find(token);
    ids.push_back(it == ids_.end() ? kUnknown : it->second);
  }
  if (ids.empty()) ids.push_back(kUnknown);
  return ids;
}

int TextVocabulary::CountUnknown(absl::string_view text) const {
  int unknown = 0;
  for (const std::string& token : TokenizeCaption(text)) unknown += ids_.count(token) == 0;
  return unknown;
}

}  // namespace smd
