// Binary encoders and decoders of dataset_format.h (shards, subjects, stats). The JSON
// manifest and the Dataset reader are in dataset_manifest.cc.
#include "core/data/dataset_format.h"

#include <algorithm>
#include <cstring>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/util/byte_io.h"
#include "core/util/checksum.h"
#include "core/util/status_macros.h"

namespace smd {
namespace {

constexpr char kShardMagic[8] = {'S', 'M', 'D', 'S', 'H', 'A', 'R', 'D'};
constexpr char kSubjectsMagic[8] = {'S', 'M', 'D', 'S', 'U', 'B', 'J', 'S'};
constexpr char kStatsMagic[8] = {'S', 'M', 'D', 'S', 'T', 'A', 'T', 'S'};

// Plausibility bounds that keep a corrupted-but-CRC-valid size from allocating wildly.
constexpr uint32_t kMaxK = 1 << 16;
constexpr uint32_t kMaxFrames = 1 << 20;
constexpr uint32_t kMaxCaptions = 1 << 12;

void Seal(ByteWriter& w) {
  const uint32_t crc = Crc32(w.bytes().data(), w.size());
  w.PutU32(crc);
}

// Checks the trailing CRC and the magic and version, and returns a reader positioned after
// the version over the bytes before the CRC.
absl::StatusOr<ByteReader> Open(absl::string_view bytes, const std::string& source,
                                const char (&magic)[8], absl::string_view what) {
  if (bytes.size() < sizeof magic + 8) {
    return absl::DataLossError(absl::StrCat(source, ": truncated ", what, " file (",
                                            bytes.size(), " bytes)"));
  }
  uint32_t stored;
  std::memcpy(&stored, bytes.data() + bytes.size() - 4, 4);
  const uint32_t crc = Crc32(bytes.data(), bytes.size() - 4);
  if (stored != crc) {
    return absl::DataLossError(absl::StrFormat(
        "%s: checksum mismatch (stored %08x, computed %08x): the %s file is corrupted", source,
        stored, crc, what));
  }
  if (std::memcmp(bytes.data(), magic, sizeof magic) != 0) {
    return absl::DataLossError(absl::StrCat(source, ": not an smd ", what, " file (bad magic)"));
  }
  ByteReader r(bytes.substr(sizeof magic, bytes.size() - sizeof magic - 4), source);
  SMD_ASSIGN_OR_RETURN(uint32_t version, r.GetU32("version"));
  if (version != kShardFormatVersion) {
    return absl::DataLossError(absl::StrCat(source, ": ", what, " format version ", version,
                                            " is not supported (this build reads ",
                                            kShardFormatVersion, ")"));
  }
  return r;
}

absl::StatusOr<uint32_t> GetBounded(ByteReader& r, absl::string_view field, uint32_t max) {
  SMD_ASSIGN_OR_RETURN(uint32_t v, r.GetU32(field));
  if (v > max) {
    return absl::DataLossError(
        absl::StrCat(r.source(), ": implausible ", field, " ", v, " (at most ", max, ")"));
  }
  return v;
}

absl::Status ExpectEnd(const ByteReader& r) {
  if (r.remaining() != 0) {
    return absl::DataLossError(
        absl::StrCat(r.source(), ": ", r.remaining(), " unexpected bytes after the last record"));
  }
  return absl::OkStatus();
}

}  // namespace

std::string EncodeShard(int k, const std::vector<SampleRecord>& records) {
  ByteWriter w;
  w.PutRaw(kShardMagic, sizeof kShardMagic);
  w.PutU32(kShardFormatVersion);
  w.PutU32(static_cast<uint32_t>(k));
  w.PutU32(static_cast<uint32_t>(records.size()));
  for (const SampleRecord& rec : records) {
    w.PutString(rec.sample_id);
    w.PutString(rec.subject);
    w.PutString(rec.clip_id);
    w.PutI32(rec.action_id);
    w.PutI32(rec.first_frame);
    w.PutU32(static_cast<uint32_t>(rec.rows.rows()));
    w.PutU32(static_cast<uint32_t>(rec.captions.size()));
    for (const std::string& c : rec.captions) w.PutString(c);
    w.PutArray(rec.ground_origin.data(), 3);
    w.PutArray(rec.rows.data(), static_cast<size_t>(rec.rows.size()));
  }
  Seal(w);
  return w.Release();
}

absl::StatusOr<std::vector<SampleRecord>> DecodeShard(absl::string_view bytes,
                                                      const std::string& source) {
  SMD_ASSIGN_OR_RETURN(ByteReader r, Open(bytes, source, kShardMagic, "shard"));
  SMD_ASSIGN_OR_RETURN(uint32_t k, GetBounded(r, "k", kMaxK));
  SMD_ASSIGN_OR_RETURN(uint32_t count, r.GetU32("record count"));
  const size_t row_values = (size_t{k} + 2) * 3;
  std::vector<SampleRecord> records;
  // A record takes at least 40 bytes (three empty strings, four u32/i32, the origin): a
  // header's count cannot make this reserve more than the file could hold.
  records.reserve(std::min<size_t>(count, r.remaining() / 40));
  for (uint32_t i = 0; i < count; ++i) {
    SampleRecord rec;
    SMD_ASSIGN_OR_RETURN(rec.sample_id, r.GetString("sample id"));
    SMD_ASSIGN_OR_RETURN(rec.subject, r.GetString("subject"));
    SMD_ASSIGN_OR_RETURN(rec.clip_id, r.GetString("clip id"));
    SMD_ASSIGN_OR_RETURN(rec.action_id, r.GetI32("action id"));
    SMD_ASSIGN_OR_RETURN(rec.first_frame, r.GetI32("first frame"));
    SMD_ASSIGN_OR_RETURN(uint32_t frames, GetBounded(r, "frame count", kMaxFrames));
    SMD_ASSIGN_OR_RETURN(uint32_t captions, GetBounded(r, "caption count", kMaxCaptions));
    for (uint32_t c = 0; c < captions; ++c) {
      SMD_ASSIGN_OR_RETURN(std::string caption, r.GetString("caption"));
      rec.captions.push_back(std::move(caption));
    }
    SMD_RETURN_IF_ERROR(r.GetArray("ground origin", rec.ground_origin.data(), 3));
    if (size_t{frames} * row_values * 4 > r.remaining()) {
      return absl::DataLossError(absl::StrCat(source, ": record ", i, " (", rec.sample_id,
                                              ") claims ", frames, " frames, more than remain"));
    }
    rec.rows.resize(frames, static_cast<Eigen::Index>(row_values));
    SMD_RETURN_IF_ERROR(r.GetArray("x0 rows", rec.rows.data(), frames * row_values));
    records.push_back(std::move(rec));
  }
  SMD_RETURN_IF_ERROR(ExpectEnd(r));
  return records;
}

std::string EncodeSubjects(int k, const std::vector<SubjectRecord>& subjects) {
  ByteWriter w;
  w.PutRaw(kSubjectsMagic, sizeof kSubjectsMagic);
  w.PutU32(kShardFormatVersion);
  w.PutU32(static_cast<uint32_t>(k));
  w.PutU32(static_cast<uint32_t>(subjects.size()));
  for (const SubjectRecord& s : subjects) {
    w.PutString(s.subject);
    w.PutString(s.split);
    w.PutU32(static_cast<uint32_t>(s.shape.size()));
    w.PutArray(s.shape.data(), s.shape.size());
    w.PutArray(s.tpose.data(), static_cast<size_t>(k) * 3);
    w.PutU32(static_cast<uint32_t>(s.posed.rows()));
    w.PutArray(s.posed.data(), static_cast<size_t>(s.posed.size()));
  }
  Seal(w);
  return w.Release();
}

absl::StatusOr<std::vector<SubjectRecord>> DecodeSubjects(absl::string_view bytes,
                                                          const std::string& source) {
  SMD_ASSIGN_OR_RETURN(ByteReader r, Open(bytes, source, kSubjectsMagic, "subjects"));
  SMD_ASSIGN_OR_RETURN(uint32_t k, GetBounded(r, "k", kMaxK));
  SMD_ASSIGN_OR_RETURN(uint32_t count, r.GetU32("subject count"));
  std::vector<SubjectRecord> subjects;
  for (uint32_t i = 0; i < count; ++i) {
    SubjectRecord s;
    SMD_ASSIGN_OR_RETURN(s.subject, r.GetString("subject"));
    SMD_ASSIGN_OR_RETURN(s.split, r.GetString("split"));
    SMD_ASSIGN_OR_RETURN(uint32_t shape_size, GetBounded(r, "shape size", 4096));
    s.shape.resize(shape_size);
    SMD_RETURN_IF_ERROR(r.GetArray("shape", s.shape.data(), shape_size));
    s.tpose.resize(1, Eigen::Index{k} * 3);
    SMD_RETURN_IF_ERROR(r.GetArray("T-pose coefficients", s.tpose.data(), size_t{k} * 3));
    SMD_ASSIGN_OR_RETURN(uint32_t posed, GetBounded(r, "posed count", kMaxFrames));
    if (size_t{posed} * k * 12 > r.remaining()) {
      return absl::DataLossError(absl::StrCat(source, ": subject ", s.subject, " claims ",
                                              posed, " posed meshes, more than remain"));
    }
    s.posed.resize(posed, Eigen::Index{k} * 3);
    SMD_RETURN_IF_ERROR(r.GetArray("posed coefficients", s.posed.data(), size_t{posed} * k * 3));
    subjects.push_back(std::move(s));
  }
  SMD_RETURN_IF_ERROR(ExpectEnd(r));
  return subjects;
}

std::string EncodeStats(const NormalizationStats& stats) {
  ByteWriter w;
  w.PutRaw(kStatsMagic, sizeof kStatsMagic);
  w.PutU32(kShardFormatVersion);
  w.PutU32(static_cast<uint32_t>(stats.k));
  w.PutU64(static_cast<uint64_t>(stats.frames));
  w.PutArray(stats.mean.data(), static_cast<size_t>(stats.mean.size()));
  w.PutArray(stats.std.data(), static_cast<size_t>(stats.std.size()));
  Seal(w);
  return w.Release();
}

absl::StatusOr<NormalizationStats> DecodeStats(absl::string_view bytes,
                                               const std::string& source) {
  SMD_ASSIGN_OR_RETURN(ByteReader r, Open(bytes, source, kStatsMagic, "stats"));
  NormalizationStats stats;
  SMD_ASSIGN_OR_RETURN(uint32_t k, GetBounded(r, "k", kMaxK));
  stats.k = static_cast<int>(k);
  SMD_ASSIGN_OR_RETURN(uint64_t frames, r.GetU64("frames"));
  stats.frames = static_cast<int64_t>(frames);
  const size_t values = (size_t{k} + 2) * 3;
  stats.mean.resize(static_cast<Eigen::Index>(values));
  stats.std.resize(static_cast<Eigen::Index>(values));
  SMD_RETURN_IF_ERROR(r.GetArray("mean", stats.mean.data(), values));
  SMD_RETURN_IF_ERROR(r.GetArray("std", stats.std.data(), values));
  SMD_RETURN_IF_ERROR(ExpectEnd(r));
  return stats;
}

}  // namespace smd
