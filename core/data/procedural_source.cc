#include "core/data/procedural_source.h"

#include <cmath>
#include <random>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/data/dataset_builder.h"
#include "core/data/split.h"
#include "core/motion/procedural_motion.h"
#include "core/util/status_macros.h"

namespace smd {

ProceduralMotionSource::ProceduralMotionSource(const BodyModel& body,
                                               ProceduralSourceOptions options)
    : body_(body), options_(std::move(options)) {}

int64_t ProceduralMotionSource::num_clips() const {
  return int64_t{options_.num_subjects} * kNumActions * options_.clips_per_action;
}

std::vector<std::string> ProceduralMotionSource::ActionNames() const { return smd::ActionNames(); }

std::string ProceduralMotionSource::SubjectId(int subject) {
  return absl::StrFormat("procedural/s%04d", subject);
}

std::vector<float> ProceduralMotionSource::SubjectShape(int subject) const {
  // Seeded by a hash of (seed, subject) so subjects are independent of one another and of
  // how many there are.
  std::mt19937 rng(static_cast<uint32_t>(
      SubjectHash(absl::StrCat("shape/", options_.seed, "/", subject))));
  std::vector<float> shape(body_.shape_components.size());
  for (size_t j = 0; j < shape.size(); ++j) {
    // 24 random bits -> [0, 1) exactly in float: the same on every platform.
    const float u = static_cast<float>(rng() >> 8) * (1.0f / 16777216.0f);
    const ShapeComponent& c = body_.shape_components[j];
    shape[j] = c.min_value + u * (c.max_value - c.min_value);
  }
  return shape;
}

int ProceduralMotionSource::ClipFrames() const {
  // GenerateProceduralClip's rule: duration x fps, rounded.
  const double seconds = options_.duration_seconds > 0 ? options_.duration_seconds
                                                       : ProceduralClipSpec{}.duration_seconds;
  return static_cast<int>(std::round(seconds * options_.fps));
}

int64_t ProceduralMotionSource::SamplesInSplit(Split split, const SplitRatios& ratios, int window,
                                               int stride, int min_frames) const {
  const int frames = ClipFrames();
  if (frames < min_frames) return 0;
  const int64_t per_clip = static_cast<int64_t>(WindowStarts(frames, window, stride).size());
  int64_t subjects = 0;
  for (int s = 0; s < options_.num_subjects; ++s) {
    if (AssignSplit(SubjectId(s), ratios) == split) ++subjects;
  }
  return subjects * kNumActions * options_.clips_per_action * per_clip;
}

absl::StatusOr<MotionClip> ProceduralMotionSource::Clip(int64_t index) const {
  if (index < 0 || index >= num_clips()) {
    return absl::OutOfRangeError(absl::StrCat("procedural clip ", index, " of ", num_clips()));
  }
  const int per_subject = kNumActions * options_.clips_per_action;
  const int subject = static_cast<int>(index / per_subject);
  const int action = static_cast<int>(index % per_subject) / options_.clips_per_action;
  const int rep = static_cast<int>(index % options_.clips_per_action);
  const std::vector<float> shape = SubjectShape(subject);
  const uint32_t seed = static_cast<uint32_t>(
      SubjectHash(absl::StrCat("clip/", options_.seed, "/", subject, "/", action, "/", rep)));
  ProceduralClipSpec spec = SampleProceduralSpec(static_cast<Action>(action), shape, seed);
  spec.fps = options_.fps;
  if (options_.duration_seconds > 0) spec.duration_seconds = options_.duration_seconds;
  spec.subject = SubjectId(subject);
  SMD_ASSIGN_OR_RETURN(MotionClip clip, GenerateProceduralClip(body_, spec));
  clip.id = absl::StrFormat("%s/%s/%02d", SubjectId(subject), smd::ActionNames()[action], rep);
  clip.subject = SubjectId(subject);
  return clip;
}

}  // namespace smd
