#include "core/motion/motion_descriptions.h"

#include <cctype>
#include <utility>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "core/util/file_util.h"
#include "core/util/status_macros.h"

namespace smd {

absl::StatusOr<std::map<std::string, std::string>> ParseDescriptionsTsv(absl::string_view text,
                                                                        absl::string_view source) {
  std::map<std::string, std::string> descriptions;
  int line_number = 0;
  for (absl::string_view line : absl::StrSplit(text, '\n')) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (absl::StripAsciiWhitespace(line).empty()) continue;
    const size_t tab = line.find('\t');
    if (tab == absl::string_view::npos) {
      return absl::InvalidArgumentError(
          absl::StrCat(source, ":", line_number, ": expected clip<TAB>description"));
    }
    const std::string clip(absl::StripAsciiWhitespace(line.substr(0, tab)));
    const std::string description(absl::StripAsciiWhitespace(line.substr(tab + 1)));
    if (line_number == 1 && clip == "clip") continue;  // header
    if (clip.empty()) {
      return absl::InvalidArgumentError(absl::StrCat(source, ":", line_number, ": empty clip id"));
    }
    if (!descriptions.emplace(clip, description).second) {
      return absl::InvalidArgumentError(
          absl::StrCat(source, ":", line_number, ": clip '", clip, "' is listed twice"));
    }
  }
  return descriptions;
}

absl::StatusOr<std::map<std::string, std::string>> ReadDescriptionsTsv(const std::string& path) {
  SMD_ASSIGN_OR_RETURN(const std::string text, ReadFileToString(path));
  return ParseDescriptionsTsv(text, path);
}

std::string ActionLabelFromDescription(absl::string_view description) {
  std::vector<std::string> words;
  std::string word;
  for (char c : description) {
    if (std::isalpha(static_cast<unsigned char>(c))) {
      word.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
    } else if (!word.empty()) {
      words.push_back(std::move(word));
      word.clear();
    }
  }
  if (!word.empty()) words.push_back(std::move(word));
  // Word forms -> class. Checked in description order so "slow walk" is a walk and
  // "jump up to grab" a jump.
  static const std::pair<const char*, const char*> kForms[] = {
      {"walk", "walk"},       {"walks", "walk"},     {"walking", "walk"},
      {"stride", "walk"},     {"run", "run"},        {"runs", "run"},
      {"running", "run"},     {"jog", "run"},        {"jogs", "run"},
      {"jogging", "run"},     {"jump", "jump"},      {"jumps", "jump"},
      {"hop", "jump"},        {"hops", "jump"},      {"hopping", "jump"},
      {"sit", "sit"},         {"sits", "sit"},       {"sitting", "sit"},
      {"stand", "sit"},       {"stretch", "stretch"}, {"stretches", "stretch"},
      {"stretching", "stretch"}, {"throw", "throw"}, {"throws", "throw"},
      {"throwing", "throw"},  {"kick", "kick"},      {"kicks", "kick"},
      {"kicking", "kick"},    {"wave", "wave"},      {"waves", "wave"},
      {"waving", "wave"},     {"gesture", "wave"},   {"gestures", "wave"},
      {"crawl", "crawl"},     {"crawls", "crawl"},   {"crawling", "crawl"},
  };
  for (size_t i = 0; i < words.size(); ++i) {
    if ((words[i] == "jumping" || words[i] == "jump") && i + 1 < words.size() &&
        (words[i + 1] == "jacks" || words[i + 1] == "jack")) {
      return "jumping_jacks";
    }
    if (words[i] == "jumping") return "jump";
    for (const auto& [form, label] : kForms) {
      if (words[i] == form) return label;
    }
  }
  return "other";
}

}  // namespace smd
