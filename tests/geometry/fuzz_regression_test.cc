// Inputs the mesh fuzzers (fuzz/obj_fuzzer.cc, fuzz/ply_fuzzer.cc) found problems with.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/geometry/obj_io.h"
#include "core/geometry/ply_io.h"
#include "tests/testing/fuzz_corpus.h"

namespace smd {
namespace {

using ::testing::HasSubstr;

// A face index past int32 wrapped to a negative face index that the range check let
// through, so ParseObj returned a mesh indexing before its first vertex.
TEST(ObjFuzzRegression, FaceIndexBeyondInt32IsRefused) {
  const std::string text = testing::FuzzCorpusFile("obj", "regress-face-index-overflow.obj");
  ASSERT_FALSE(text.empty());
  absl::StatusOr<Mesh> mesh = ParseObj(text, "fuzz.obj");
  ASSERT_FALSE(mesh.ok());
  EXPECT_EQ(mesh.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(mesh.status().message(), HasSubstr("out of range"));

  absl::StatusOr<Mesh> small = ParseObj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3000000000\n", "big.obj");
  ASSERT_FALSE(small.ok());
  EXPECT_EQ(small.status().message(), "big.obj:4: face index 3000000000 is out of range");
}

struct PlyRegression {
  const char* file;
  const char* message;  // what the old parser did instead is in the comment beside each
};

class PlyFuzzRegression : public ::testing::TestWithParam<PlyRegression> {};

TEST_P(PlyFuzzRegression, IsRefusedWithAClearError) {
  const std::string bytes = testing::FuzzCorpusFile("ply", GetParam().file);
  ASSERT_FALSE(bytes.empty()) << GetParam().file;
  absl::StatusOr<Mesh> mesh = ParsePly(bytes, "fuzz.ply");
  ASSERT_FALSE(mesh.ok());
  EXPECT_EQ(mesh.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(mesh.status().message(), HasSubstr(GetParam().message));
}

INSTANTIATE_TEST_SUITE_P(
    Inputs, PlyFuzzRegression,
    ::testing::Values(
        // A float list-count type holding 2.8e20: converting it to int64 was UB.
        PlyRegression{"regress-float-list-count.ply", "bad list length"},
        // A float vertex index of 1e30: the same conversion, before the range check.
        PlyRegression{"regress-float-vertex-index.ply",
                      "face 0: vertex index 1e+30 out of range (file has 3 vertices)"},
        // 'element vertex 100000000000000' with no body: reserved 1.2 PB (allocation failure).
        PlyRegression{"regress-huge-vertex-count.ply", "vertex 0: file is truncated"},
        // An ASCII element of 10^15 rows without properties at the end of the file: each row
        // read nothing and succeeded, so parsing ran for days (a fuzzer timeout).
        PlyRegression{"regress-element-without-properties.ply",
                      "element 'junk' has 1000000000000000 rows but no properties"}));

}  // namespace
}  // namespace smd
