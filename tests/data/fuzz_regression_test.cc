// Inputs the dataset fuzzers (fuzz/dataset_shard_fuzzer.cc, fuzz/dataset_manifest_fuzzer.cc)
// found problems with.
#include <gtest/gtest.h>

#include "core/data/dataset_format.h"
#include "fuzz/fuzz_util.h"
#include "tests/testing/fuzz_corpus.h"

namespace smd {
namespace {

// A subject with no shape coefficients: decoding copied 0 bytes into the empty vector's
// null data() with memcpy, undefined behaviour (UBSan: "null pointer passed as argument 1").
// The file is otherwise truncated, so it is refused; an empty shape itself is valid.
TEST(DatasetFuzzRegression, SubjectWithEmptyShape) {
  const std::string file = testing::FuzzCorpusFile("dataset_shard", "regress-empty-shape-memcpy.smdsubjects");
  ASSERT_FALSE(file.empty());
  const std::string bytes = fuzz::BinaryInput(reinterpret_cast<const uint8_t*>(file.data()), file.size());
  absl::StatusOr<std::vector<SubjectRecord>> subjects = DecodeSubjects(bytes, "fuzz.smdsubjects");
  ASSERT_FALSE(subjects.ok());
  EXPECT_EQ(subjects.status().code(), absl::StatusCode::kDataLoss);

  SubjectRecord s;
  s.subject = "s1";
  s.split = "train";
  s.tpose = FrameBatch::Zero(1, 6);
  s.posed = FrameBatch::Zero(0, 6);
  absl::StatusOr<std::vector<SubjectRecord>> back = DecodeSubjects(EncodeSubjects(2, {s}), "s");
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_TRUE((*back)[0].shape.empty());
}

}  // namespace
}  // namespace smd
