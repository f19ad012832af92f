// HumanML3D's text annotations and split lists, for users who have the dataset.
//
//   SMD_ASSIGN_OR_RETURN(std::vector<HumanMl3dCaption> captions,
//                        ReadHumanMl3dText("HumanML3D/texts/000021.txt"));
//   SMD_ASSIGN_OR_RETURN(std::vector<std::string> train, ReadSplitList("HumanML3D/train.txt"));
//
// A text file has one caption per line, `caption#tokens#start#end`: tokens are
// space-separated "word/POS" pairs, start and end are seconds into the clip, with 0.0 (or
// "nan", which the dataset also contains) meaning the whole clip. A split list has one
// clip id per line.
#ifndef SMD_CORE_DATA_HUMANML3D_H_
#define SMD_CORE_DATA_HUMANML3D_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace smd {

struct HumanMl3dCaption {
  std::string caption;              // e.g. "a man walks forward and turns left."
  std::vector<std::string> tokens;  // e.g. {"a/DET", "man/NOUN", ...}
  double start_seconds = 0;         // 0 and 0: the whole clip
  double end_seconds = 0;

  bool whole_clip() const { return start_seconds == 0 && end_seconds == 0; }
};

// Parses a text file's lines (blank lines skipped, '\r' removed). A caption containing
// '#' is kept whole: the last three '#'-separated fields are tokens, start and end.
// INVALID_ARGUMENT "source:line: problem" for fewer than four fields, an empty caption,
// a start or end that is not a number, negative, or an end before its start (unless the
// end is 0: "to the end"), and for a file without captions.
absl::StatusOr<std::vector<HumanMl3dCaption>> ParseHumanMl3dText(absl::string_view text,
                                                                 absl::string_view source);
// Reads and parses a text file; NOT_FOUND if it does not exist.
absl::StatusOr<std::vector<HumanMl3dCaption>> ReadHumanMl3dText(const std::string& path);

// Parses a split list: one id per line, surrounding whitespace trimmed, blank lines
// skipped, order kept. INVALID_ARGUMENT "source:line: problem" for an id containing
// whitespace or an id listed twice.
absl::StatusOr<std::vector<std::string>> ParseSplitList(absl::string_view text,
                                                        absl::string_view source);
absl::StatusOr<std::vector<std::string>> ReadSplitList(const std::string& path);

}  // namespace smd

#endif  // SMD_CORE_DATA_HUMANML3D_H_
