// The procedural motion library (core/motion/procedural_motion.h) as a MotionSource:
// `num_subjects` bodies with seeded random shapes, each doing `clips_per_action` clips of
// every action class.
//
//   ProceduralSourceOptions o{.num_subjects = 120, .clips_per_action = 3, .seed = 1};
//   ProceduralMotionSource source(body, o);        // 120 x 10 x 3 = 3,600 clips
//   SMD_ASSIGN_OR_RETURN(MotionClip c, source.Clip(17));
//
// Clip i is subject i / (A c), action (i / c) % A, repetition i % c (A = 10 actions), with
// id "procedural/s0001/walk/02" and subject "procedural/s0001". Subject s's shape
// coefficient j is uniform in [min_value, max_value] of the body's component j, drawn from
// mt19937 bits seeded by (seed, s): a subject keeps its body when subjects are added.
#ifndef SMD_CORE_DATA_PROCEDURAL_SOURCE_H_
#define SMD_CORE_DATA_PROCEDURAL_SOURCE_H_

#include <cstdint>
#include <string>
#include <vector>

#include "core/body/body_model.h"
#include "core/data/motion_source.h"
#include "core/data/split.h"

namespace smd {

struct ProceduralSourceOptions {
  int num_subjects = 100;
  int clips_per_action = 3;
  uint64_t seed = 0;
  double fps = 20;
  double duration_seconds = 0;  // 0: the library's per-spec duration
};

// Thread-safe (const after construction). `body` must outlive the source.
class ProceduralMotionSource : public MotionSource {
 public:
  ProceduralMotionSource(const BodyModel& body, ProceduralSourceOptions options);

  std::string name() const override { return "procedural"; }
  int64_t num_clips() const override;
  absl::StatusOr<MotionClip> Clip(int64_t index) const override;
  std::vector<std::string> ActionNames() const override;

  const ProceduralSourceOptions& options() const { return options_; }
  // Subject s's shape coefficients [S].
  std::vector<float> SubjectShape(int subject) const;
  static std::string SubjectId(int subject);
  // The frames of every clip (they all last the same: duration_seconds, or the library's
  // 4 s, at fps).
  int ClipFrames() const;
  // How many samples the dataset builder cuts from the clips of subjects in `split`
  // (WindowStarts of ClipFrames per clip; none if a clip is under min_frames), before
  // mirroring, without generating a clip: what real capture is weighed against
  // (core/data/capture_mix.h).
  int64_t SamplesInSplit(Split split, const SplitRatios& ratios, int window, int stride,
                         int min_frames) const;

 private:
  const BodyModel& body_;
  const ProceduralSourceOptions options_;
};

}  // namespace smd

#endif  // SMD_CORE_DATA_PROCEDURAL_SOURCE_H_
