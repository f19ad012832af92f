#include "core/data/babel.h"

#include <nlohmann/json.hpp>

#include "absl/strings/str_cat.h"
#include "core/util/file_util.h"
#include "core/util/status_macros.h"

namespace smd {
namespace {

// Segments end a little past "dur" in the released files (rounding of frame times).
constexpr double kDurationSlackSeconds = 0.1;

absl::Status FieldError(absl::string_view where, absl::string_view field,
                        absl::string_view problem) {
  return absl::InvalidArgumentError(absl::StrCat(where, ": ", field, ": ", problem));
}

absl::StatusOr<BabelSegment> ParseLabel(const nlohmann::json& label, const std::string& where,
                                        const std::string& field, bool timed, double duration) {
  if (!label.is_object()) return FieldError(where, field, "must be an object");
  BabelSegment segment;
  const auto proc = label.find("proc_label");
  if (proc == label.end() || !proc->is_string()) {
    return FieldError(where, absl::StrCat(field, ".proc_label"), "missing or not a string");
  }
  segment.proc_label = proc->get<std::string>();
  if (auto raw = label.find("raw_label"); raw != label.end() && raw->is_string()) {
    segment.raw_label = raw->get<std::string>();
  }
  if (auto cat = label.find("act_cat"); cat != label.end() && !cat->is_null()) {
    if (!cat->is_array()) {
      return FieldError(where, absl::StrCat(field, ".act_cat"), "must be a list of strings");
    }
    for (const nlohmann::json& c : *cat) {
      if (!c.is_string()) {
        return FieldError(where, absl::StrCat(field, ".act_cat"), "must be a list of strings");
      }
      segment.act_cat.push_back(c.get<std::string>());
    }
  }
  if (!timed) {
    segment.start_seconds = 0;
    segment.end_seconds = duration;
    return segment;
  }
  for (const char* key : {"start_t", "end_t"}) {
    const auto t = label.find(key);
    if (t == label.end() || !t->is_number()) {
      return FieldError(where, absl::StrCat(field, ".", key), "missing or not a number");
    }
    (key[0] == 's' ? segment.start_seconds : segment.end_seconds) = t->get<double>();
  }
  if (segment.start_seconds > segment.end_seconds || segment.start_seconds < -kDurationSlackSeconds ||
      segment.end_seconds > duration + kDurationSlackSeconds) {
    return FieldError(where, field,
                      absl::StrCat("segment [", segment.start_seconds, ", ", segment.end_seconds,
                                   "] s is empty or outside the sequence's [0, ", duration, "] s"));
  }
  return segment;
}

absl::Status ParseLabels(const nlohmann::json& ann, const std::string& where,
                         const std::string& field, bool timed, double duration,
                         std::vector<BabelSegment>* segments) {
  if (!ann.is_object()) return FieldError(where, field, "must be an object or null");
  const auto labels = ann.find("labels");
  if (labels == ann.end() || !labels->is_array()) {
    return FieldError(where, absl::StrCat(field, ".labels"), "missing or not a list");
  }
  for (size_t i = 0; i < labels->size(); ++i) {
    SMD_ASSIGN_OR_RETURN(BabelSegment segment,
                         ParseLabel((*labels)[i], where, absl::StrCat(field, ".labels[", i, "]"),
                                    timed, duration));
    segments->push_back(std::move(segment));
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<std::vector<BabelSequence>> ParseBabel(absl::string_view json_text,
                                                      absl::string_view source) {
  const nlohmann::json doc = nlohmann::json::parse(json_text.begin(), json_text.end(), nullptr,
                                                   /*allow_exceptions=*/false);
  if (doc.is_discarded()) return absl::InvalidArgumentError(absl::StrCat(source, ": malformed JSON"));
  if (!doc.is_object()) {
    return absl::InvalidArgumentError(
        absl::StrCat(source, ": expected an object keyed by sequence id"));
  }
  std::vector<BabelSequence> sequences;
  for (auto it = doc.begin(); it != doc.end(); ++it) {  // std::map order: sorted ids
    const std::string where = absl::StrCat(source, ": seq '", it.key(), "'");
    const nlohmann::json& seq = *it;
    if (!seq.is_object()) return FieldError(where, "value", "must be an object");
    BabelSequence out;
    out.seq_id = it.key();
    if (auto p = seq.find("feat_p"); p != seq.end() && p->is_string()) {
      out.feat_p = p->get<std::string>();
    }
    const auto dur = seq.find("dur");
    if (dur == seq.end() || !dur->is_number() || dur->get<double>() < 0) {
      return FieldError(where, "dur", "missing, not a number or negative");
    }
    out.duration_seconds = dur->get<double>();
    const auto frame_ann = seq.find("frame_ann");
    if (frame_ann != seq.end() && !frame_ann->is_null()) {
      out.frame_level = true;
      SMD_RETURN_IF_ERROR(ParseLabels(*frame_ann, where, "frame_ann", /*timed=*/true,
                                      out.duration_seconds, &out.segments));
    } else {
      const auto seq_ann = seq.find("seq_ann");
      if (seq_ann == seq.end() || seq_ann->is_null()) {
        return FieldError(where, "seq_ann", "missing (and frame_ann is null)");
      }
      SMD_RETURN_IF_ERROR(ParseLabels(*seq_ann, where, "seq_ann", /*timed=*/false,
                                      out.duration_seconds, &out.segments));
    }
    sequences.push_back(std::move(out));
  }
  return sequences;
}

absl::StatusOr<std::vector<BabelSequence>> ReadBabelFile(const std::string& path) {
  SMD_ASSIGN_OR_RETURN(const std::string text, ReadFileToString(path));
  return ParseBabel(text, path);
}

}  // namespace smd
