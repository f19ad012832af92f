#include "core/data/humanml3d.h"

#include <cmath>
#include <set>

#include "absl/strings/ascii.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "core/util/file_util.h"
#include "core/util/status_macros.h"

namespace smd {
namespace {

// A time field: seconds >= 0; "nan" (as the dataset writes some) means 0.
absl::StatusOr<double> ParseSeconds(absl::string_view field, absl::string_view where,
                                    absl::string_view name) {
  const absl::string_view f = absl::StripAsciiWhitespace(field);
  double value = 0;
  if (!absl::SimpleAtod(f, &value)) {
    return absl::InvalidArgumentError(
        absl::StrCat(where, ": ", name, " time '", f, "' is not a number"));
  }
  if (std::isnan(value)) return 0.0;
  if (!std::isfinite(value) || value < 0) {
    return absl::InvalidArgumentError(
        absl::StrCat(where, ": ", name, " time ", f, " must be finite and >= 0 seconds"));
  }
  return value;
}

}  // namespace

absl::StatusOr<std::vector<HumanMl3dCaption>> ParseHumanMl3dText(absl::string_view text,
                                                                 absl::string_view source) {
  std::vector<HumanMl3dCaption> captions;
  int line_number = 0;
  for (absl::string_view line : absl::StrSplit(text, '\n')) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (absl::StripAsciiWhitespace(line).empty()) continue;
    const std::string where = absl::StrCat(source, ":", line_number);
    std::vector<absl::string_view> fields = absl::StrSplit(line, '#');
    if (fields.size() < 4) {
      return absl::InvalidArgumentError(absl::StrCat(
          where, ": expected caption#tokens#start#end, found ", fields.size(), " field(s)"));
    }
    const size_t n = fields.size();
    HumanMl3dCaption caption;
    caption.caption = std::string(absl::StripAsciiWhitespace(
        absl::StrJoin(std::vector<absl::string_view>(fields.begin(), fields.end() - 3), "#")));
    if (caption.caption.empty()) {
      return absl::InvalidArgumentError(absl::StrCat(where, ": empty caption"));
    }
    caption.tokens = absl::StrSplit(fields[n - 3], ' ', absl::SkipEmpty());
    SMD_ASSIGN_OR_RETURN(caption.start_seconds, ParseSeconds(fields[n - 2], where, "start"));
    SMD_ASSIGN_OR_RETURN(caption.end_seconds, ParseSeconds(fields[n - 1], where, "end"));
    if (caption.end_seconds != 0 && caption.end_seconds < caption.start_seconds) {
      return absl::InvalidArgumentError(absl::StrCat(where, ": end ", caption.end_seconds,
                                                     " s is before start ",
                                                     caption.start_seconds, " s"));
    }
    captions.push_back(std::move(caption));
  }
  if (captions.empty()) {
    return absl::InvalidArgumentError(absl::StrCat(source, ": no captions"));
  }
  return captions;
}

absl::StatusOr<std::vector<HumanMl3dCaption>> ReadHumanMl3dText(const std::string& path) {
  SMD_ASSIGN_OR_RETURN(const std::string text, ReadFileToString(path));
  return ParseHumanMl3dText(text, path);
}

absl::StatusOr<std::vector<std::string>> ParseSplitList(absl::string_view text,
                                                        absl::string_view source) {
  std::vector<std::string> ids;
  std::set<std::string> seen;
  int line_number = 0;
  for (absl::string_view line : absl::StrSplit(text, '\n')) {
    ++line_number;
    const absl::string_view id = absl::StripAsciiWhitespace(line);
    if (id.empty()) continue;
    for (char c : id) {
      if (absl::ascii_isspace(static_cast<unsigned char>(c))) {
        return absl::InvalidArgumentError(absl::StrCat(
            source, ":", line_number, ": id '", id, "' contains whitespace (one id per line)"));
      }
    }
    if (!seen.insert(std::string(id)).second) {
      return absl::InvalidArgumentError(
          absl::StrCat(source, ":", line_number, ": id '", id, "' is listed twice"));
    }
    ids.emplace_back(id);
  }
  return ids;
}

absl::StatusOr<std::vector<std::string>> ReadSplitList(const std::string& path) {
  SMD_ASSIGN_OR_RETURN(const std::string text, ReadFileToString(path));
  return ParseSplitList(text, path);
}

}  // namespace smd
