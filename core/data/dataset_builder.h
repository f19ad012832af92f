// Builds the spectral training dataset (dataset_format.h) from a MotionSource: every clip
// resampled to the dataset fps, posed in one batched forward pass, canonicalised and
// transformed to k coefficients (canonical_motion.h), cut into windows, optionally
// mirrored (mirror.h), assigned to a split by subject (split.h), and written in shards;
// then the subjects file, the training-split statistics and, last, the manifest.
//
//   DatasetBuildOptions options;
//   options.out_dir = "out/data-procedural";
//   options.k = 256;
//   SMD_ASSIGN_OR_RETURN(DatasetBuildReport report, BuildDataset(body, basis, source, options));
//
// Deterministic: the same inputs and options give byte-identical files for any
// num_threads (clips are made in parallel but consumed in index order; statistics are
// accumulated in that order in double).
#ifndef SMD_CORE_DATA_DATASET_BUILDER_H_
#define SMD_CORE_DATA_DATASET_BUILDER_H_

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/body/body_model.h"
#include "core/data/dataset_format.h"
#include "core/data/motion_source.h"
#include "core/data/split.h"
#include "core/spectral/spectral_basis.h"

namespace smd {

struct DatasetBuildOptions {
  std::string out_dir;
  int k = 256;                // spectral coefficients per axis
  double fps = 20;            // clips are resampled to this rate
  int window = 120;           // frames per sample (6 s at 20 fps); shorter clips: one sample
  int stride = 60;            // frames between window starts
  double min_seconds = 1.0;   // shorter clips are dropped
  SplitRatios split_ratios;
  bool mirror = false;        // also write each clip's mirror image as subject "<id>~m"
  int num_threads = 2;        // worker threads making clips; results do not depend on it
  uint64_t seed = 0;          // recorded in the manifest (the source is already seeded)
  int64_t shard_bytes = 64ll << 20;  // a shard is closed once it reaches this size
  int posed_per_subject = 4;  // posed meshes kept per subject for the shape encoder
  bool progress = true;       // progress bar on stderr
  // Real capture in the source (CaptureMixSource::Plan()): recorded in the manifest, its
  // train_fraction computed from the samples written.
  std::optional<CaptureManifest> capture;
};

// Where the time went, summed over worker threads (seconds), and what was made.
struct DatasetBuildReport {
  int64_t clips_read = 0;
  int64_t clips_used = 0;
  int64_t clips_dropped = 0;  // shorter than min_seconds
  int64_t samples = 0;        // including mirrored ones
  int64_t frames = 0;
  int64_t bytes = 0;          // every file written
  int64_t subjects = 0;
  double wall_seconds = 0;
  double source_seconds = 0;     // MotionSource::Clip (motion generation or import)
  double pose_seconds = 0;       // resampling and the batched forward pass
  double transform_seconds = 0;  // canonicalisation, mirroring, spectral transform
  double write_seconds = 0;      // encoding and writing files (main thread)
};

// Builds the dataset into options.out_dir (created if missing; an existing manifest and
// shards there are removed first, so a failed build never leaves a dataset that looks
// complete). REQUIRES: basis computed on body's topology with basis.k() >= options.k;
// body.vertex_mirror and joint_mirror present if options.mirror.
// INVALID_ARGUMENT for bad options or a mismatched basis; FAILED_PRECONDITION if no
// sample lands in the training split (the statistics need one); the source's errors and
// file errors as they come, naming the clip or file.
absl::StatusOr<DatasetBuildReport> BuildDataset(const BodyModel& body, const SpectralBasis& basis,
                                                const MotionSource& source,
                                                const DatasetBuildOptions& options);

// Window start frames for a clip of `frames` frames: 0, stride, 2 stride, ... while the
// window fits, plus one window ending at the last frame if the strided ones miss it.
// A clip of at most `window` frames gives {0} (one shorter window).
std::vector<int> WindowStarts(int frames, int window, int stride);

}  // namespace smd

#endif  // SMD_CORE_DATA_DATASET_BUILDER_H_
