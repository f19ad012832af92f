// BABEL's action labels (babel_v1.0 train.json / val.json), as action segments per AMASS
// sequence, for users who have the dataset.
//
//   SMD_ASSIGN_OR_RETURN(std::vector<BabelSequence> seqs, ReadBabelFile("babel/train.json"));
//   for (const BabelSegment& s : seqs[0].segments) { s.start_seconds; s.act_cat; }
//
// The file is one JSON object keyed by sequence id:
//   {"12906": {"feat_p": "CMU/CMU/86/86_05_poses.npz", "dur": 77.0,
//              "seq_ann": {"labels": [{"proc_label": "walk", "raw_label": "walking",
//                                      "act_cat": ["walk"]}]},
//              "frame_ann": {"labels": [{"proc_label": "walk", "act_cat": ["walk"],
//                                        "start_t": 0.0, "end_t": 3.5}, ...]} or null}}
// Frame-level labels, where present, give the segments; otherwise each sequence-level
// label becomes one segment spanning the whole sequence [0, dur].
#ifndef SMD_CORE_DATA_BABEL_H_
#define SMD_CORE_DATA_BABEL_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace smd {

struct BabelSegment {
  double start_seconds = 0;
  double end_seconds = 0;
  std::vector<std::string> act_cat;  // action categories, e.g. {"walk", "turn"}; may be empty
  std::string proc_label;            // processed free-text label, e.g. "walk forward"
  std::string raw_label;             // annotator's text ("" when absent)
};

struct BabelSequence {
  std::string seq_id;
  std::string feat_p;   // the AMASS file it labels, relative to AMASS's root
  double duration_seconds = 0;
  bool frame_level = false;  // segments come from frame_ann (else from seq_ann)
  std::vector<BabelSegment> segments;  // in file order
};

// Parses a BABEL JSON file's text; sequences sorted by seq_id. INVALID_ARGUMENT starting
// with `source` and naming the sequence and field (e.g. "seq '12906': frame_ann.labels[2]
// .start_t") for malformed JSON, a top level that is not an object, a missing or
// non-numeric "dur", labels that are not a list of objects, act_cat that is not a list of
// strings (null is taken as empty), a segment with start > end or outside [0, dur] by more
// than 0.1 s, or a missing "proc_label".
absl::StatusOr<std::vector<BabelSequence>> ParseBabel(absl::string_view json_text,
                                                      absl::string_view source);
// Reads and parses a file; NOT_FOUND if it does not exist.
absl::StatusOr<std::vector<BabelSequence>> ReadBabelFile(const std::string& path);

}  // namespace smd

#endif  // SMD_CORE_DATA_BABEL_H_
