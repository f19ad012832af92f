#include "core/body/body_model_file.h"

#include <cstring>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/body/procedural_body.h"
#include "core/util/checksum.h"
#include "core/util/file_util.h"
#include "tests/testing/synthetic_body.h"

namespace smd {
namespace {

using ::testing::HasSubstr;
using ::smd::testing::MakeSyntheticBody;

void ExpectSameBody(const BodyModel& a, const BodyModel& b) {
  EXPECT_EQ(a.id, b.id);
  EXPECT_EQ(a.v_template, b.v_template);
  EXPECT_EQ(a.faces, b.faces);
  EXPECT_EQ(a.shapedirs, b.shapedirs);
  EXPECT_EQ(a.posedirs.rows() * a.posedirs.cols(), b.posedirs.rows() * b.posedirs.cols());
  if (a.has_pose_correctives()) EXPECT_EQ(a.posedirs, b.posedirs);
  EXPECT_EQ(a.j_regressor.rows(), b.j_regressor.rows());
  EXPECT_EQ(a.j_regressor.cols(), b.j_regressor.cols());
  EXPECT_EQ(a.j_regressor.nonZeros(), b.j_regressor.nonZeros());
  EXPECT_EQ(Eigen::MatrixXf(a.j_regressor), Eigen::MatrixXf(b.j_regressor));
  EXPECT_EQ(a.weights, b.weights);
  EXPECT_EQ(a.parents, b.parents);
  EXPECT_EQ(a.joint_names, b.joint_names);
  EXPECT_EQ(a.vertex_mirror, b.vertex_mirror);
  EXPECT_EQ(a.joint_mirror, b.joint_mirror);
  ASSERT_EQ(a.shape_components.size(), b.shape_components.size());
  for (size_t i = 0; i < a.shape_components.size(); ++i) {
    EXPECT_EQ(a.shape_components[i].name, b.shape_components[i].name);
    EXPECT_EQ(a.shape_components[i].description, b.shape_components[i].description);
    EXPECT_EQ(a.shape_components[i].min_value, b.shape_components[i].min_value);
    EXPECT_EQ(a.shape_components[i].max_value, b.shape_components[i].max_value);
  }
}

void ExpectDataLoss(absl::string_view bytes, const std::string& fragment) {
  const absl::StatusOr<BodyModel> decoded = DecodeBodyModel(bytes, "test.smdbody");
  ASSERT_FALSE(decoded.ok());
  EXPECT_EQ(decoded.status().code(), absl::StatusCode::kDataLoss) << decoded.status();
  EXPECT_THAT(std::string(decoded.status().message()), HasSubstr("test.smdbody"));
  EXPECT_THAT(std::string(decoded.status().message()), HasSubstr(fragment));
}

// Overwrites the u32 at `offset` and recomputes the trailing checksum, so the decoder's
// field checks (not the checksum) have to catch the change.
std::string PatchU32(std::string bytes, size_t offset, uint32_t value) {
  std::memcpy(&bytes[offset], &value, 4);
  const uint32_t crc = Crc32(bytes.data(), bytes.size() - 4);
  std::memcpy(&bytes[bytes.size() - 4], &crc, 4);
  return bytes;
}

TEST(BodyModelFile, RoundTripIsExact) {
  for (const testing::SyntheticBodyOptions& options :
       {testing::SyntheticBodyOptions{}, testing::SyntheticBodyOptions{.pose_correctives = false},
        testing::SyntheticBodyOptions{.num_shape_components = 0, .mirrors = false}}) {
    const BodyModel body = MakeSyntheticBody(options);
    const std::string bytes = EncodeBodyModel(body);
    absl::StatusOr<BodyModel> decoded = DecodeBodyModel(bytes, "memory");
    ASSERT_TRUE(decoded.ok()) << decoded.status();
    ExpectSameBody(body, *decoded);
    EXPECT_EQ(EncodeBodyModel(*decoded), bytes);
  }
}

TEST(BodyModelFile, SaveAndLoad) {
  const BodyModel body = MakeSyntheticBody();
  const std::string path = ::testing::TempDir() + "/body_model_file_test/body.smdbody";
  ASSERT_TRUE(SaveBodyModel(body, path).ok());
  absl::StatusOr<BodyModel> loaded = LoadBodyModel(path);
  ASSERT_TRUE(loaded.ok()) << loaded.status();
  ExpectSameBody(body, *loaded);
  absl::StatusOr<std::string> bytes = ReadFileToString(path);
  ASSERT_TRUE(bytes.ok());
  EXPECT_EQ(*bytes, EncodeBodyModel(body));
}

TEST(BodyModelFile, MissingFileIsNotFound) {
  EXPECT_EQ(LoadBodyModel(::testing::TempDir() + "/no/such.smdbody").status().code(),
            absl::StatusCode::kNotFound);
}

TEST(BodyModelFile, FlippedByteIsDataLoss) {
  const std::string bytes = EncodeBodyModel(MakeSyntheticBody());
  for (size_t offset : {size_t{9}, size_t{40}, bytes.size() / 2, bytes.size() - 1}) {
    std::string corrupted = bytes;
    corrupted[offset] ^= 0x10;
    ExpectDataLoss(corrupted, "checksum mismatch");
  }
}

TEST(BodyModelFile, TruncatedFileIsDataLoss) {
  const std::string bytes = EncodeBodyModel(MakeSyntheticBody());
  for (size_t size : {size_t{0}, size_t{5}, size_t{12}, size_t{100}, bytes.size() - 1}) {
    const absl::StatusOr<BodyModel> decoded =
        DecodeBodyModel(absl::string_view(bytes).substr(0, size), "test.smdbody");
    ASSERT_FALSE(decoded.ok());
    EXPECT_EQ(decoded.status().code(), absl::StatusCode::kDataLoss) << size;
    EXPECT_THAT(std::string(decoded.status().message()), HasSubstr("test.smdbody"));
  }
}

TEST(BodyModelFile, TruncationWithValidChecksumIsDataLoss) {
  // A writer bug rather than a disk error: the bytes end early but carry a valid CRC.
  std::string bytes = EncodeBodyModel(MakeSyntheticBody());
  bytes.resize(bytes.size() - 40);
  const uint32_t crc = Crc32(bytes.data(), bytes.size());
  bytes.append(reinterpret_cast<const char*>(&crc), 4);
  ExpectDataLoss(bytes, "truncated while reading");
}

TEST(BodyModelFile, WrongVersionIsDataLoss) {
  const std::string bytes = EncodeBodyModel(MakeSyntheticBody());
  ExpectDataLoss(PatchU32(bytes, /*offset=*/8, kBodyFormatVersion + 1), "version 2");
}

TEST(BodyModelFile, BadMagicIsDataLoss) {
  std::string bytes = EncodeBodyModel(MakeSyntheticBody());
  bytes[0] = 'X';
  ExpectDataLoss(bytes, "bad magic");
}

TEST(BodyModelFile, ImplausibleSizesAreDataLoss) {
  const std::string bytes = EncodeBodyModel(MakeSyntheticBody());
  // Offset 12 is N; a huge N must fail on the size check, not allocate.
  ExpectDataLoss(PatchU32(bytes, /*offset=*/12, 0xFFFFFFF0u), "implausible sizes");
  // Offset 24 is P (posedirs columns).
  ExpectDataLoss(PatchU32(bytes, /*offset=*/24, 7), "posedirs has 7 columns");
}

TEST(BodyModelFile, DecodeValidatesTheModel) {
  BodyModel body = MakeSyntheticBody();
  body.parents[3] = 4;
  const absl::StatusOr<BodyModel> decoded = DecodeBodyModel(EncodeBodyModel(body), "bad.smdbody");
  EXPECT_EQ(decoded.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(decoded.status().message()), HasSubstr("bad.smdbody"));
  EXPECT_THAT(std::string(decoded.status().message()), HasSubstr("parents[3]"));
}

TEST(BodyModelFile, HashIsStableAndContentSensitive) {
  const BodyModel body = MakeSyntheticBody();
  const uint64_t hash = BodyModelHash(body);
  EXPECT_EQ(hash, BodyModelHash(MakeSyntheticBody()));
  BodyModel changed = body;
  changed.v_template(0, 0) += 1e-6f;
  EXPECT_NE(hash, BodyModelHash(changed));
  changed = body;
  changed.shape_components[0].description += ".";
  EXPECT_NE(hash, BodyModelHash(changed));
  changed = body;
  changed.id = "other";
  EXPECT_NE(hash, BodyModelHash(changed));
}

TEST(BodyModelFile, ProceduralBodyRoundTrips) {
  absl::StatusOr<BodyModel> body = BuildProceduralBody();
  ASSERT_TRUE(body.ok()) << body.status();
  const std::string bytes = EncodeBodyModel(*body);
  absl::StatusOr<BodyModel> decoded = DecodeBodyModel(bytes, "procedural.smdbody");
  ASSERT_TRUE(decoded.ok()) << decoded.status();
  ExpectSameBody(*body, *decoded);
  EXPECT_EQ(EncodeBodyModel(*decoded), bytes);
  // Deterministic construction: a second build has the same body-model id hash.
  absl::StatusOr<BodyModel> again = BuildProceduralBody();
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(BodyModelHash(*again), BodyModelHash(*body));
}

}  // namespace
}  // namespace smd
