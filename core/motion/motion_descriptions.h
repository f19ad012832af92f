// Free-text descriptions of motion clips (e.g. CMU's "walk", "run/jog", "jump, balance")
// read from a TSV file, and the action label derived from a description.
//
//   SMD_ASSIGN_OR_RETURN(auto descriptions, ReadDescriptionsTsv("cmu-mocap/descriptions.tsv"));
//   ActionLabelFromDescription("slow walk");      // "walk"
//   ActionLabelFromDescription("run/jog");        // "run"
//   ActionLabelFromDescription("salsa dance");    // "other"
#ifndef SMD_CORE_MOTION_MOTION_DESCRIPTIONS_H_
#define SMD_CORE_MOTION_MOTION_DESCRIPTIONS_H_

#include <map>
#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace smd {

// Parses `clip<TAB>description` lines into clip -> description. A first line
// "clip<TAB>description" is a header and skipped; blank lines are skipped; a trailing '\r'
// is removed. INVALID_ARGUMENT "source:line: problem" for a line without a tab, an empty
// clip id or a clip listed twice.
absl::StatusOr<std::map<std::string, std::string>> ParseDescriptionsTsv(absl::string_view text,
                                                                        absl::string_view source);
// Reads and parses a TSV file; NOT_FOUND if it does not exist.
absl::StatusOr<std::map<std::string, std::string>> ReadDescriptionsTsv(const std::string& path);

// The action class of a description: the first word (lower-cased; words split at
// anything but letters) that names one of smd's classes -- walk, run (also jog), jump
// (also hop), sit (also sit down / stand up), stretch, throw, kick, wave (also gesture),
// crawl, jumping_jacks ("jumping jacks") -- or "other" if none does.
std::string ActionLabelFromDescription(absl::string_view description);

}  // namespace smd

#endif  // SMD_CORE_MOTION_MOTION_DESCRIPTIONS_H_
