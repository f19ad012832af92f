// Several MotionSources read as one, clip after clip: the procedural library followed by
// real capture (core/data/capture_mix.h) for one dataset build.
//
//   ConcatenatedMotionSource mixed("procedural+capture", {&procedural, capture.get()});
//   SMD_ASSIGN_OR_RETURN(DatasetBuildReport r, BuildDataset(body, basis, mixed, options));
//
// Clip i is clip i of the first source, then clip i - n0 of the second, and so on. The
// action names whose ids come first are the first source's, then any further names of
// the others in order; clips keep their own ids, which must not collide across sources.
#ifndef SMD_CORE_DATA_CONCATENATED_SOURCE_H_
#define SMD_CORE_DATA_CONCATENATED_SOURCE_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/data/motion_source.h"

namespace smd {

// Thread-safe if every part is. The parts are not owned and must outlive this source.
class ConcatenatedMotionSource : public MotionSource {
 public:
  ConcatenatedMotionSource(std::string name, std::vector<const MotionSource*> parts);

  std::string name() const override { return name_; }
  int64_t num_clips() const override { return total_; }
  // OUT_OF_RANGE outside [0, num_clips()); otherwise the part's answer.
  absl::StatusOr<MotionClip> Clip(int64_t index) const override;
  std::vector<std::string> ActionNames() const override;

 private:
  // Constant after construction.
  const std::string name_;
  const std::vector<const MotionSource*> parts_;
  std::vector<int64_t> first_;  // [parts]: the index of each part's clip 0
  int64_t total_ = 0;
};

}  // namespace smd

#endif  // SMD_CORE_DATA_CONCATENATED_SOURCE_H_
