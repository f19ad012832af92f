// Inputs the BVH and retarget-mapping fuzzers (fuzz/bvh_fuzzer.cc,
// fuzz/joint_mapping_fuzzer.cc) found problems with.
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/motion/bvh.h"
#include "tests/testing/fuzz_corpus.h"

namespace smd {
namespace {

using ::testing::HasSubstr;

absl::Status ParseCorpusBvh(const std::string& name) {
  const std::string text = testing::FuzzCorpusFile("bvh", name);
  EXPECT_FALSE(text.empty()) << name;
  return ParseBvh(text, "fuzz.bvh").status();
}

// "Frames: 1000000000" allocated frames x channels doubles (48 GB) before reading a line.
TEST(BvhFuzzRegression, FrameCountBeyondTheFileIsRefusedBeforeAllocating) {
  absl::Status s = ParseCorpusBvh("regress-huge-frame-count.bvh");
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(s.message(), HasSubstr("'Frames: 1000000000' but the file has only 2 lines after the header"));
}

// "Frame Time: 1e300" parsed, and resampling the clip converted 2e301 frames to int (UB).
TEST(BvhFuzzRegression, AbsurdFrameTimeIsRefused) {
  absl::Status s = ParseCorpusBvh("regress-huge-frame-time.bvh");
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(s.message(), HasSubstr("frame time 1e+300 s is implausible (at most 10 s)"));
}

// Joints nested 30,000 deep overflowed the stack of the recursive hierarchy parser.
TEST(BvhFuzzRegression, DeepNestingIsRefusedNotAStackOverflow) {
  absl::Status s = ParseCorpusBvh("regress-deep-nesting.bvh");
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(s.message(), HasSubstr("is nested more than 256 levels deep"));

  std::string deep = "HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\n";
  for (int i = 0; i < 100000; ++i) deep += "JOINT b\n{\nOFFSET 0 0 0\n";
  EXPECT_EQ(ParseBvh(deep, "deep.bvh").status().code(), absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace smd
