// Real capture as smd train-evaluator and smd eval motion read it: the options --bvh-dir,
// --descriptions, --captions and --mapping, and the sources they open.
//
//   CaptureArgs capture;
//   AddCaptureOptions(cmd, &capture);
//   ...
//   SMD_ASSIGN_OR_RETURN(auto sources, OpenCaptureSources(body, capture));
#ifndef SMD_TOOLS_SMD_CAPTURE_SOURCES_H_
#define SMD_TOOLS_SMD_CAPTURE_SOURCES_H_

#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "absl/status/statusor.h"
#include "core/body/body_model.h"
#include "core/data/motion_source.h"

namespace smd::tools {

struct CaptureArgs {
  std::vector<std::string> bvh_dirs;
  std::string descriptions;  // for the folders without their own descriptions.tsv
  std::string captions;      // human-written sentences by clip file stem
  std::vector<std::string> mappings;
};

void AddCaptureOptions(CLI::App* cmd, CaptureArgs* args);

// The descriptions TSV of the clips in `dir`: the folder's own descriptions.tsv when it has
// one (the CMU data's bvh-mb/ does), `fallback` (--descriptions) otherwise.
std::string FolderDescriptions(const std::string& dir, const std::string& fallback);

// One source per --bvh-dir, retargeted onto `body` (which must outlive them) at 20 fps
// without the CMU conversions' leading T-pose frame, each clip's --captions sentence added
// to its own captions. A folder's own descriptions.tsv describes its clips (the CMU data's
// bvh-mb/ has one); --descriptions serves the others. INVALID_ARGUMENT for --bvh-dir
// without --mapping; the readers' errors, naming the file, otherwise.
absl::StatusOr<std::vector<std::unique_ptr<MotionSource>>> OpenCaptureSources(const BodyModel& body,
                                                                              const CaptureArgs& args);

}  // namespace smd::tools

#endif  // SMD_TOOLS_SMD_CAPTURE_SOURCES_H_
