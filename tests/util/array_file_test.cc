#include "core/util/array_file.h"

#include <gtest/gtest.h>

#include "core/util/byte_io.h"
#include "core/util/checksum.h"

namespace smd {
namespace {

constexpr char kMagic[] = "SMDTESTS";

NpzArrays SomeArrays() {
  NpzArrays a;
  a["weights/layer.0"] = MakeNpyArray<float>({2, 3}, {1, 2, 3, 4, 5, 6});
  a["faces"] = MakeNpyArray<int64_t>({1, 3}, {0, 1, 2});
  a["meta"] = MakeStringArray(R"({"k": 8})");
  a["empty"] = MakeNpyArray<float>({0, 3}, std::vector<float>{});
  return a;
}

// The bytes with their CRC-32 recomputed, so that a test reaches the checks behind it.
std::string WithFixedCrc(std::string bytes) {
  bytes.resize(bytes.size() - 4);
  const uint32_t crc = Crc32(bytes.data(), bytes.size());
  bytes.append(reinterpret_cast<const char*>(&crc), 4);
  return bytes;
}

TEST(ArrayFile, RoundTripsEveryArrayAndWritesTheSameBytesTwice) {
  const NpzArrays arrays = SomeArrays();
  absl::StatusOr<std::string> bytes = FormatArrayFile(kMagic, 3, arrays);
  ASSERT_TRUE(bytes.ok()) << bytes.status();
  EXPECT_EQ(*bytes, *FormatArrayFile(kMagic, 3, arrays));
  absl::StatusOr<NpzArrays> back = ParseArrayFile(*bytes, "m.smdtest", kMagic, 3);
  ASSERT_TRUE(back.ok()) << back.status();
  ASSERT_EQ(back->size(), arrays.size());
  for (const auto& [name, array] : arrays) {
    const NpyArray& b = back->at(name);
    EXPECT_EQ(b.dtype, array.dtype) << name;
    EXPECT_EQ(b.shape, array.shape) << name;
    EXPECT_EQ(b.data, array.data) << name;
  }
  absl::StatusOr<std::string> meta = GetStringArray(*back, "meta", "m.smdtest");
  ASSERT_TRUE(meta.ok());
  EXPECT_EQ(*meta, R"({"k": 8})");
  EXPECT_EQ(GetStringArray(*back, "faces", "m.smdtest").status().code(), absl::StatusCode::kDataLoss);
  EXPECT_EQ(GetStringArray(*back, "absent", "m.smdtest").status().code(), absl::StatusCode::kNotFound);
}

TEST(ArrayFile, RefusesAnotherKindVersionOrCorruptionNamingTheFile) {
  const std::string bytes = *FormatArrayFile(kMagic, 3, SomeArrays());
  auto parse = [](const std::string& b) { return ParseArrayFile(b, "m.smdtest", kMagic, 3).status(); };

  absl::Status other_kind = ParseArrayFile(bytes, "m.smdtest", "SMDOTHER", 3).status();
  EXPECT_EQ(other_kind.code(), absl::StatusCode::kDataLoss);
  EXPECT_NE(other_kind.message().find("m.smdtest: not a SMDOTHER file"), std::string::npos) << other_kind;

  absl::Status version = ParseArrayFile(bytes, "m.smdtest", kMagic, 4).status();
  EXPECT_EQ(version.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_NE(version.message().find("format version 3, this build reads version 4"), std::string::npos) << version;

  std::string flipped = bytes;
  flipped[bytes.size() / 2] ^= 0x04;
  EXPECT_NE(parse(flipped).message().find("checksum mismatch"), std::string::npos);
  EXPECT_EQ(parse(bytes.substr(0, 10)).code(), absl::StatusCode::kDataLoss);
  EXPECT_EQ(parse("").code(), absl::StatusCode::kDataLoss);
}

TEST(ArrayFile, RefusesMalformedPayloadsBehindACorrectChecksum) {
  // A payload of its own making: count, then (name, .npy size, .npy).
  auto file = [](uint32_t count, const std::vector<std::pair<std::string, std::string>>& entries,
                 const std::string& tail = "") {
    ByteWriter payload;
    payload.PutU32(count);
    for (const auto& [name, npy] : entries) {
      payload.PutString(name);
      payload.PutU64(npy.size());
      payload.PutRaw(npy.data(), npy.size());
    }
    payload.PutRaw(tail.data(), tail.size());
    ByteWriter w;
    w.PutRaw(kMagic, 8);
    w.PutU32(3);
    w.PutU64(payload.size());
    w.PutRaw(payload.bytes().data(), payload.size());
    w.PutU32(0);
    return WithFixedCrc(w.Release());
  };
  auto parse = [](const std::string& b) { return ParseArrayFile(b, "m.smdtest", kMagic, 3).status(); };
  const std::string npy = FormatNpy(MakeNpyArray<float>({2}, {1, 2}));
  ASSERT_TRUE(parse(file(1, {{"a", npy}})).ok());

  absl::Status twice = parse(file(2, {{"a", npy}, {"a", npy}}));
  EXPECT_EQ(twice.code(), absl::StatusCode::kDataLoss);
  EXPECT_NE(twice.message().find("appears twice"), std::string::npos) << twice;
  EXPECT_NE(parse(file(1, {{"", npy}})).message().find("empty name"), std::string::npos);
  absl::Status more = parse(file(2, {{"a", npy}}));
  EXPECT_EQ(more.code(), absl::StatusCode::kDataLoss);
  EXPECT_NE(more.message().find("truncated"), std::string::npos) << more;
  EXPECT_NE(parse(file(1, {{"a", npy}}, "xyz")).message().find("3 bytes after the last array"), std::string::npos);
  absl::Status bad_array = parse(file(1, {{"weights", npy.substr(0, npy.size() - 1)}}));
  EXPECT_EQ(bad_array.code(), absl::StatusCode::kDataLoss);
  EXPECT_NE(bad_array.message().find("m.smdtest: array \"weights\""), std::string::npos) << bad_array;
  // An .npy size beyond the file: truncated, never read past the end.
  std::string huge = file(1, {{"a", npy}});
  const size_t size_at = 8 + 4 + 8 + 4 + 4 + 1;
  const uint64_t big = 1ull << 62;
  huge.replace(size_at, 8, reinterpret_cast<const char*>(&big), 8);
  EXPECT_NE(parse(WithFixedCrc(huge)).message().find("truncated"), std::string::npos);
}

TEST(ArrayFile, AnEmptyNameCannotBeWritten) {
  NpzArrays a;
  a[""] = MakeNpyArray<float>({1}, std::vector<float>{1});
  EXPECT_EQ(FormatArrayFile(kMagic, 1, a).status().code(), absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace smd
