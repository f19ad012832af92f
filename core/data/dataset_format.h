// The on-disk training dataset: sharded binary sample files, a subjects file, a
// normalisation-stats file and a JSON manifest, all in one directory.
//
//   out/data-procedural/
//     manifest.json              written last, atomically: the dataset exists iff it does
//     train-00000.smdshard ...   samples (x0 rows, unnormalised) of one split per shard
//     subjects.smdsubjects       per subject: shape, T-pose and posed mesh coefficients
//     stats.smdstats             per-(row, axis) mean and std over the training split
//
//   SMD_ASSIGN_OR_RETURN(Dataset data, OpenDataset("out/data-procedural"));
//   for (int s = 0; s < data.num_shards(); ++s) {
//     SMD_ASSIGN_OR_RETURN(std::vector<SampleRecord> records, data.ReadShard(s));
//   }
//
// Binary files are little-endian (core/util/byte_io.h) and end in a CRC-32 of every byte
// before it. Shard layout:
//
//   magic "SMDSHARD" (8) | u32 version | u32 k | u32 record count | record x count | u32 crc
//   record: string sample id | string subject | string clip id | i32 action id |
//           i32 first frame | u32 frame count F | u32 caption count | string x count |
//           f32[3] ground origin | f32[F * (k + 2) * 3] x0 rows (frame, row, axis)
//
// Subjects: magic "SMDSUBJS" | u32 version | u32 k | u32 count | per subject: string id |
//   string split | u32 S | f32[S] shape | f32[k * 3] T-pose | u32 P | f32[P * k * 3] posed
//   | u32 crc.  Stats: magic "SMDSTATS" | u32 version | u32 k | u64 frames |
//   f32[(k + 2) * 3] mean | f32[(k + 2) * 3] std | u32 crc.
#ifndef SMD_CORE_DATA_DATASET_FORMAT_H_
#define SMD_CORE_DATA_DATASET_FORMAT_H_

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/spectral/transform.h"

namespace smd {

inline constexpr uint32_t kShardFormatVersion = 1;
inline constexpr uint32_t kDatasetFormatVersion = 1;
inline constexpr char kManifestFileName[] = "manifest.json";
inline constexpr char kSubjectsFileName[] = "subjects.smdsubjects";
inline constexpr char kStatsFileName[] = "stats.smdstats";

// One training sample: a window of one clip.
struct SampleRecord {
  std::string sample_id;  // "<clip id>@<first frame>", unique in the dataset
  std::string subject;
  std::string clip_id;
  int32_t action_id = -1;   // index into DatasetManifest::action_names, -1 if none
  int32_t first_frame = 0;  // where the window starts in the clip, at the dataset fps
  std::vector<std::string> captions;
  Eigen::Vector3f ground_origin = Eigen::Vector3f::Zero();  // see MotionSample
  FrameBatch rows;  // [F, (k + 2) * 3] x0, unnormalised (see canonical_motion.h)
  int num_frames() const { return static_cast<int>(rows.rows()); }
};

// One body identity: the shape condition and shape-encoder inputs, all canonical
// (pelvis-centred, root rotation removed) spectral coefficients at k.
struct SubjectRecord {
  std::string subject;
  std::string split;        // "train", "val" or "test"
  std::vector<float> shape;  // [S] body-model shape coefficients
  FrameBatch tpose;          // [1, k * 3] the T-pose mesh
  FrameBatch posed;          // [P, k * 3] posed meshes taken from the subject's clips
};

// Per-(row, axis) statistics of x0 rows over the training split. Rows 0..k-1 are the
// spectral coefficients the model normalises; rows k, k + 1 (root rotation and
// translation) are recorded for reference and, per the paper's code, not normalised.
struct NormalizationStats {
  int k = 0;
  int64_t frames = 0;     // training frames the statistics were taken over
  Eigen::VectorXf mean;   // [(k + 2) * 3]
  Eigen::VectorXf std;    // [(k + 2) * 3], floored at kMinStd
};
inline constexpr float kMinStd = 1e-6f;  // metres: coefficients that never vary stay finite

struct ShardInfo {
  std::string file;   // name inside the dataset directory
  std::string split;
  uint64_t bytes = 0;
  uint32_t crc32 = 0;  // CRC-32 of the whole file
  int64_t records = 0;
  int64_t frames = 0;
};

// Counts of one split; mirrored clips and subjects count as clips and subjects of their own.
struct SplitCounts {
  int64_t samples = 0;   // windows
  int64_t clips = 0;     // clips that gave at least one window
  int64_t subjects = 0;
  int64_t frames = 0;
  std::map<std::string, int64_t> samples_per_action;
};

// Real capture mixed into a dataset of another source (core/data/capture_mix.h says how
// the weight is met). Counts are before mirroring: a mirrored dataset holds twice as many.
struct CaptureManifest {
  double weight = 0;          // asked for: the fraction of training samples that are capture
  double train_fraction = 0;  // reached: capture / all training samples
  int64_t clips = 0;          // real clips used
  std::map<std::string, int64_t> windows;  // per split: windows cut from those clips
  std::map<std::string, int64_t> samples;  // per split: windows x the bodies each is posed on
  std::map<std::string, std::vector<std::string>> performers;  // per split: subject ids
};

struct DatasetManifest {
  int format_version = kDatasetFormatVersion;
  std::string source;  // "procedural", "bvh", "amass", "procedural+capture"
  std::string body_model_id;
  uint64_t body_model_hash = 0;      // BodyModelHash (core/body/body_model_file.h)
  uint64_t basis_topology_hash = 0;  // SpectralBasis::topology_hash
  int num_vertices = 0;
  int k = 0;
  double fps = 0;
  int window = 0;
  int stride = 0;
  uint64_t seed = 0;
  bool mirrored = false;
  double split_ratios[3] = {0.8, 0.1, 0.1};  // train, val, test
  std::map<std::string, SplitCounts> splits;  // "train", "val", "test"
  std::vector<std::string> action_names;
  std::vector<ShardInfo> shards;
  std::string stats_file = kStatsFileName;
  std::string subjects_file = kSubjectsFileName;
  uint64_t stats_bytes = 0, subjects_bytes = 0;
  uint32_t stats_crc32 = 0, subjects_crc32 = 0;
  std::optional<CaptureManifest> capture;  // absent: no real capture mixed in
};

// Encoders give deterministic bytes. Decoders check the trailing CRC first, then the
// magic, version and sizes; any problem is DATA_LOSS naming `source`.
// REQUIRES (encoders): every record's rows are [F, (k + 2) * 3] (subjects: k * 3 columns).
std::string EncodeShard(int k, const std::vector<SampleRecord>& records);
absl::StatusOr<std::vector<SampleRecord>> DecodeShard(absl::string_view bytes,
                                                      const std::string& source);
std::string EncodeSubjects(int k, const std::vector<SubjectRecord>& subjects);
absl::StatusOr<std::vector<SubjectRecord>> DecodeSubjects(absl::string_view bytes,
                                                          const std::string& source);
std::string EncodeStats(const NormalizationStats& stats);
absl::StatusOr<NormalizationStats> DecodeStats(absl::string_view bytes, const std::string& source);

// The manifest as pretty-printed JSON (hashes as 16 hex digits) and back.
// INVALID_ARGUMENT naming `source` and the field if the text is not such a manifest;
// FAILED_PRECONDITION if its format version is not kDatasetFormatVersion.
std::string ManifestToJson(const DatasetManifest& manifest);
absl::StatusOr<DatasetManifest> ParseManifest(absl::string_view json_text,
                                              const std::string& source);

// A dataset directory opened for reading. Thread-compatible; reads do not cache.
class Dataset {
 public:
  const DatasetManifest& manifest() const { return manifest_; }
  const std::string& directory() const { return directory_; }
  int num_shards() const { return static_cast<int>(manifest_.shards.size()); }

  // The records of shard `index`, checked against the manifest's size and CRC and the
  // shard's own CRC: DATA_LOSS naming the shard file on any mismatch; NOT_FOUND if the
  // file is missing; OUT_OF_RANGE for a bad index.
  absl::StatusOr<std::vector<SampleRecord>> ReadShard(int index) const;
  absl::StatusOr<std::vector<SubjectRecord>> ReadSubjects() const;
  absl::StatusOr<NormalizationStats> ReadStats() const;

  // The sample with this id (linear scan over shards); NOT_FOUND if none.
  absl::StatusOr<SampleRecord> FindSample(absl::string_view sample_id) const;
  // The sample at global position `index` in shard order; OUT_OF_RANGE if none.
  absl::StatusOr<SampleRecord> SampleAt(int64_t index) const;

 private:
  friend absl::StatusOr<Dataset> OpenDataset(const std::string& directory);
  std::string directory_;
  DatasetManifest manifest_;
};

// Reads and parses DIR/manifest.json. NOT_FOUND if there is none (e.g. the build did not
// finish); otherwise as ParseManifest.
absl::StatusOr<Dataset> OpenDataset(const std::string& directory);

// Reads `path` and checks its size and CRC-32 against the manifest's: DATA_LOSS naming
// the file on a mismatch.
absl::StatusOr<std::string> ReadCheckedFile(const std::string& path, uint64_t bytes,
                                            uint32_t crc32);

}  // namespace smd

#endif  // SMD_CORE_DATA_DATASET_FORMAT_H_
