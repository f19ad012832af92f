// Fuzzes the dataset's binary files (core/data/dataset_format.h): sample shards, the
// subjects file and the normalisation stats. Input byte 0: bit 0 fixes the trailing CRC-32
// (fuzz_util.h: BinaryInput), bits 1-2 pick the decoder. Decoded records must have the
// row sizes the header's k implies and re-encode to the same bytes.
#include <cstdint>

#include "core/data/dataset_format.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const std::string bytes = smd::fuzz::BinaryInput(data, size);
  // The header's k, for the re-encoding (offset 12: after magic and version).
  uint32_t k = 0;
  if (bytes.size() >= 16) std::memcpy(&k, bytes.data() + 12, 4);
  switch ((data[0] >> 1) % 3) {
    case 0: {
      absl::StatusOr<std::vector<smd::SampleRecord>> records = smd::DecodeShard(bytes, "fuzz.smdshard");
      if (!records.ok()) return 0;
      for (const smd::SampleRecord& r : *records) {
        SMD_FUZZ_CHECK(r.rows.cols() == (int64_t{k} + 2) * 3, "record rows are (k + 2) * 3 wide");
      }
      SMD_FUZZ_CHECK(smd::EncodeShard(static_cast<int>(k), *records) == bytes, "shard round trip");
      break;
    }
    case 1: {
      absl::StatusOr<std::vector<smd::SubjectRecord>> subjects =
          smd::DecodeSubjects(bytes, "fuzz.smdsubjects");
      if (!subjects.ok()) return 0;
      for (const smd::SubjectRecord& s : *subjects) {
        SMD_FUZZ_CHECK(s.tpose.rows() == 1 && s.tpose.cols() == int64_t{k} * 3, "T-pose row");
        SMD_FUZZ_CHECK(s.posed.cols() == int64_t{k} * 3, "posed rows are k * 3 wide");
      }
      SMD_FUZZ_CHECK(smd::EncodeSubjects(static_cast<int>(k), *subjects) == bytes,
                     "subjects round trip");
      break;
    }
    default: {
      absl::StatusOr<smd::NormalizationStats> stats = smd::DecodeStats(bytes, "fuzz.smdstats");
      if (!stats.ok()) return 0;
      SMD_FUZZ_CHECK(stats->mean.size() == (int64_t{stats->k} + 2) * 3 &&
                         stats->std.size() == stats->mean.size(),
                     "stats are (k + 2) * 3 long");
      SMD_FUZZ_CHECK(smd::EncodeStats(*stats) == bytes, "stats round trip");
      break;
    }
  }
  return 0;
}
