#include "core/util/file_util.h"

#include <filesystem>

#include <gtest/gtest.h>

#include "core/util/byte_io.h"
#include "core/util/checksum.h"

namespace smd {
namespace {

TEST(FileUtil, AtomicWriteCreatesParentsAndReplacesContent) {
  const auto dir = std::filesystem::temp_directory_path() / "smd_file_util_test";
  std::filesystem::remove_all(dir);
  const std::string path = (dir / "a" / "b.bin").string();
  ASSERT_TRUE(WriteFileAtomically(path, "first").ok());
  ASSERT_TRUE(WriteFileAtomically(path, std::string("sec\0nd", 6)).ok());
  absl::StatusOr<std::string> back = ReadFileToString(path);
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(*back, std::string("sec\0nd", 6));
  // No temporary file is left behind.
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir / "a")) files += entry.is_regular_file();
  EXPECT_EQ(files, 1);
  EXPECT_EQ(ReadFileToString((dir / "missing").string()).status().code(), absl::StatusCode::kNotFound);
  std::filesystem::remove_all(dir);
}

TEST(Checksum, MatchesTheStandardCrc32CheckValue) {
  EXPECT_EQ(Crc32("123456789", 9), 0xCBF43926u);  // the CRC-32 check value
  EXPECT_EQ(Crc32("6789", 4, Crc32("12345", 5)), 0xCBF43926u);
}

TEST(ByteIo, RoundTripsAndReportsTruncation) {
  ByteWriter w;
  w.PutU32(7);
  w.PutF64(2.5);
  w.PutString("hips");
  ByteReader r(w.bytes(), "x.bin");
  EXPECT_EQ(*r.GetU32("a"), 7u);
  EXPECT_EQ(*r.GetF64("b"), 2.5);
  EXPECT_EQ(*r.GetString("c"), "hips");
  absl::StatusOr<uint32_t> past = r.GetU32("joint count");
  ASSERT_FALSE(past.ok());
  EXPECT_EQ(past.status().code(), absl::StatusCode::kDataLoss);
  EXPECT_NE(past.status().message().find("x.bin: truncated while reading joint count"),
            std::string::npos);
}

}  // namespace
}  // namespace smd
