// Where the dataset builder gets its clips: a numbered, random-access collection of
// MotionClips (the procedural library, a BVH directory, AMASS files, or a test's own).
//
//   CallbackMotionSource source("sine", /*num_clips=*/8, [&](int64_t i) { return MakeClip(i); });
//   SMD_ASSIGN_OR_RETURN(DatasetBuildReport r, BuildDataset(body, basis, source, options));
//
// Clip(i) must be a pure function of i (the same clip every call), so that a build is
// deterministic whatever the order and threads in which clips are made.
#ifndef SMD_CORE_DATA_MOTION_SOURCE_H_
#define SMD_CORE_DATA_MOTION_SOURCE_H_

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/statusor.h"
#include "core/motion/motion_clip.h"

namespace smd {

// Thread-safe: Clip may be called concurrently from several threads.
class MotionSource {
 public:
  virtual ~MotionSource() = default;
  virtual std::string name() const = 0;  // recorded in the manifest, e.g. "procedural"
  virtual int64_t num_clips() const = 0;
  // Clip `index` in [0, num_clips()). Errors are the source's (NOT_FOUND, DATA_LOSS, ...)
  // and stop the build.
  virtual absl::StatusOr<MotionClip> Clip(int64_t index) const = 0;
  // The action names whose ids should come first, in id order (e.g. the procedural
  // library's classes); actions of clips not listed get the next ids in order of first
  // appearance.
  virtual std::vector<std::string> ActionNames() const { return {}; }
};

// A source made of a count and a function. The function must be thread-safe.
class CallbackMotionSource : public MotionSource {
 public:
  using ClipFunction = std::function<absl::StatusOr<MotionClip>(int64_t)>;
  CallbackMotionSource(std::string name, int64_t num_clips, ClipFunction clip,
                       std::vector<std::string> action_names = {})
      : name_(std::move(name)),
        num_clips_(num_clips),
        clip_(std::move(clip)),
        action_names_(std::move(action_names)) {}

  std::string name() const override { return name_; }
  int64_t num_clips() const override { return num_clips_; }
  absl::StatusOr<MotionClip> Clip(int64_t index) const override { return clip_(index); }
  std::vector<std::string> ActionNames() const override { return action_names_; }

 private:
  // Constant after construction.
  const std::string name_;
  const int64_t num_clips_;
  const ClipFunction clip_;
  const std::vector<std::string> action_names_;
};

}  // namespace smd

#endif  // SMD_CORE_DATA_MOTION_SOURCE_H_
