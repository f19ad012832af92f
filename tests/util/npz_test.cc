#include "core/util/npz.h"

#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/util/checksum.h"
#include "core/util/file_util.h"

namespace smd {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

// ---- Fixture builders, written from the public format descriptions -------------------
// .npy: NumPy's format.py / NEP 1. ZIP: PKWARE APPNOTE.TXT sections 4.3.7, 4.3.12, 4.3.16.

template <typename T>
std::string Bytes(const std::vector<T>& values) {
  return std::string(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T));
}

// A version 1.0 .npy file with the header dict written out by hand.
std::string NpyFixture(const std::string& descr, bool fortran, const std::string& shape,
                       const std::string& data) {
  std::string dict = "{'descr': '" + descr + "', 'fortran_order': " +
                     (fortran ? "True" : "False") + ", 'shape': " + shape + ", }";
  const size_t total = 10 + dict.size() + 1;
  dict.append((64 - total % 64) % 64, ' ');
  dict += '\n';
  std::string out = "\x93NUMPY";
  out += '\x01';
  out += '\x00';
  out += static_cast<char>(dict.size() & 0xff);
  out += static_cast<char>(dict.size() >> 8);
  return out + dict + data;
}

void Put16(std::string* s, uint16_t v) { s->append(reinterpret_cast<const char*>(&v), 2); }
void Put32(std::string* s, uint32_t v) { s->append(reinterpret_cast<const char*>(&v), 4); }

// A zip archive of stored (method 0) entries.
std::string StoredZipFixture(const std::vector<std::pair<std::string, std::string>>& files) {
  std::string out, central;
  for (const auto& [name, data] : files) {
    const uint32_t offset = out.size();
    const uint32_t crc = Crc32(data.data(), data.size());
    Put32(&out, 0x04034b50);  // local file header signature
    Put16(&out, 20);          // version needed
    Put16(&out, 0);           // flags
    Put16(&out, 0);           // method: stored
    Put16(&out, 0);           // time
    Put16(&out, 0x21);        // date 1980-01-01
    Put32(&out, crc);
    Put32(&out, data.size());
    Put32(&out, data.size());
    Put16(&out, name.size());
    Put16(&out, 0);  // extra length
    out += name;
    out += data;

    Put32(&central, 0x02014b50);  // central directory header signature
    Put16(&central, 20);          // version made by
    Put16(&central, 20);
    Put16(&central, 0);
    Put16(&central, 0);
    Put16(&central, 0);
    Put16(&central, 0x21);
    Put32(&central, crc);
    Put32(&central, data.size());
    Put32(&central, data.size());
    Put16(&central, name.size());
    Put16(&central, 0);  // extra
    Put16(&central, 0);  // comment
    Put16(&central, 0);  // disk
    Put16(&central, 0);  // internal attributes
    Put32(&central, 0);  // external attributes
    Put32(&central, offset);
    central += name;
  }
  const uint32_t cd_offset = out.size();
  out += central;
  Put32(&out, 0x06054b50);  // end of central directory
  Put16(&out, 0);
  Put16(&out, 0);
  Put16(&out, files.size());
  Put16(&out, files.size());
  Put32(&out, central.size());
  Put32(&out, cd_offset);
  Put16(&out, 0);
  return out;
}

// Written during development by Python's zipfile exactly as numpy.savez_compressed does
// (deflated, local headers with zip64 placeholder sizes): a = float64 [0.5, -1.0] shape
// (2,), b = int64 [[1, -2], [3, 2^40]].
const char kPythonDeflatedNpz[] =
    "\x50\x4b\x03\x04\x2d\x00\x00\x00\x08\x00\x00\x00\x21\x00\xbc\xd4\xba\xa1\xff\xff\xff\xff\xff\xff\xff\xff\x05\x00\x14\x00\x61\x2e"
    "\x6e\x70\x79\x01\x00\x10\x00\x90\x00\x00\x00\x00\x00\x00\x00\x4d\x00\x00\x00\x00\x00\x00\x00\x9b\xec\x17\xea\x1b\x10\xc9\xc8\x50"
    "\xc6\x50\xad\x9e\x92\x5a\x9c\x5c\xa4\x6e\xa5\xa0\x6e\x93\x66\xa1\xae\xa3\xa0\x9e\x96\x5f\x54\x52\x94\x98\x17\x9f\x5f\x94\x92\x0a"
    "\x12\x77\x4b\xcc\x29\x4e\x05\x8a\x17\x67\x24\x16\xa4\x02\xf9\x1a\x46\x3a\x9a\x3a\x0a\xb5\x0a\x14\x00\x2e\x06\x30\x78\x60\x0f\xa1"
    "\x3f\xec\x07\x00\x50\x4b\x03\x04\x2d\x00\x00\x00\x08\x00\x00\x00\x21\x00\xe8\xd8\xc9\x2a\xff\xff\xff\xff\xff\xff\xff\xff\x05\x00"
    "\x14\x00\x62\x2e\x6e\x70\x79\x01\x00\x10\x00\xa0\x00\x00\x00\x00\x00\x00\x00\x53\x00\x00\x00\x00\x00\x00\x00\x9b\xec\x17\xea\x1b"
    "\x10\xc9\xc8\x50\xc6\x50\xad\x9e\x92\x5a\x9c\x5c\xa4\x6e\xa5\xa0\x6e\x93\x69\xa1\xae\xa3\xa0\x9e\x96\x5f\x54\x52\x94\x98\x17\x9f"
    "\x5f\x94\x92\x0a\x12\x77\x4b\xcc\x29\x4e\x05\x8a\x17\x67\x24\x16\xa4\x02\xf9\x1a\x46\x3a\x0a\x46\x9a\x3a\x0a\xb5\x0a\x64\x03\x2e"
    "\x46\x06\x08\xf8\xf7\x1f\x02\x98\x19\x90\x00\x50\x12\x00\x50\x4b\x01\x02\x2d\x03\x2d\x00\x00\x00\x08\x00\x00\x00\x21\x00\xbc\xd4"
    "\xba\xa1\x4d\x00\x00\x00\x90\x00\x00\x00\x05\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x80\x01\x00\x00\x00\x00\x61\x2e\x6e\x70"
    "\x79\x50\x4b\x01\x02\x2d\x03\x2d\x00\x00\x00\x08\x00\x00\x00\x21\x00\xe8\xd8\xc9\x2a\x53\x00\x00\x00\xa0\x00\x00\x00\x05\x00\x00"
    "\x00\x00\x00\x00\x00\x00\x00\x00\x00\x80\x01\x84\x00\x00\x00\x62\x2e\x6e\x70\x79\x50\x4b\x05\x06\x00\x00\x00\x00\x02\x00\x02\x00"
    "\x66\x00\x00\x00\x0e\x01\x00\x00\x00\x00";

std::string PythonDeflatedNpz() { return std::string(kPythonDeflatedNpz, sizeof kPythonDeflatedNpz - 1); }

// Written during development by Python's zipfile as numpy.savez (stored) and
// numpy.savez_compressed (deflated) write to a pipe, which cannot seek: every entry has
// general-purpose flag bit 3, zeros in the local header and its sizes in a data descriptor
// after the data, and zip64 extra fields (force_zip64). a = float32 [1.5, -2, 4] shape
// (3,), n = int64 scalar -7.
const char kPythonStreamedStoredNpz[] =
    "\x50\x4b\x03\x04\x2d\x00\x08\x00\x00\x00\x00\x00\x21\x00\x00\x00\x00\x00\xff\xff\xff\xff\xff\xff\xff\xff\x05\x00\x14\x00\x61\x2e"
    "\x6e\x70\x79\x01\x00\x10\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x93\x4e\x55\x4d\x50\x59\x01\x00\x76"
    "\x00\x7b\x27\x64\x65\x73\x63\x72\x27\x3a\x20\x27\x3c\x66\x34\x27\x2c\x20\x27\x66\x6f\x72\x74\x72\x61\x6e\x5f\x6f\x72\x64\x65\x72"
    "\x27\x3a\x20\x46\x61\x6c\x73\x65\x2c\x20\x27\x73\x68\x61\x70\x65\x27\x3a\x20\x28\x33\x2c\x29\x2c\x20\x7d\x20\x20\x20\x20\x20\x20"
    "\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20"
    "\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20\x0a\x00\x00\xc0\x3f\x00\x00\x00\xc0\x00"
    "\x00\x80\x40\x50\x4b\x07\x08\x0b\xc6\xe6\x35\x8c\x00\x00\x00\x00\x00\x00\x00\x8c\x00\x00\x00\x00\x00\x00\x00\x50\x4b\x03\x04\x2d"
    "\x00\x08\x00\x00\x00\x00\x00\x21\x00\x00\x00\x00\x00\xff\xff\xff\xff\xff\xff\xff\xff\x05\x00\x14\x00\x6e\x2e\x6e\x70\x79\x01\x00"
    "\x10\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x93\x4e\x55\x4d\x50\x59\x01\x00\x76\x00\x7b\x27\x64\x65"
    "\x73\x63\x72\x27\x3a\x20\x27\x3c\x69\x38\x27\x2c\x20\x27\x66\x6f\x72\x74\x72\x61\x6e\x5f\x6f\x72\x64\x65\x72\x27\x3a\x20\x46\x61"
    "\x6c\x73\x65\x2c\x20\x27\x73\x68\x61\x70\x65\x27\x3a\x20\x28\x29\x2c\x20\x7d\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20"
    "\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20"
    "\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20\x20\x0a\xf9\xff\xff\xff\xff\xff\xff\xff\x50\x4b\x07\x08\xc8\xb8"
    "\x3c\xe4\x88\x00\x00\x00\x00\x00\x00\x00\x88\x00\x00\x00\x00\x00\x00\x00\x50\x4b\x01\x02\x2d\x03\x2d\x00\x08\x00\x00\x00\x00\x00"
    "\x21\x00\x0b\xc6\xe6\x35\x8c\x00\x00\x00\x8c\x00\x00\x00\x05\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x80\x01\x00\x00\x00\x00"
    "\x61\x2e\x6e\x70\x79\x50\x4b\x01\x02\x2d\x03\x2d\x00\x08\x00\x00\x00\x00\x00\x21\x00\xc8\xb8\x3c\xe4\x88\x00\x00\x00\x88\x00\x00"
    "\x00\x05\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x80\x01\xdb\x00\x00\x00\x6e\x2e\x6e\x70\x79\x50\x4b\x05\x06\x00\x00\x00\x00"
    "\x02\x00\x02\x00\x66\x00\x00\x00\xb2\x01\x00\x00\x00\x00";
const char kPythonStreamedDeflatedNpz[] =
    "\x50\x4b\x03\x04\x2d\x00\x08\x00\x08\x00\x00\x00\x21\x00\x00\x00\x00\x00\xff\xff\xff\xff\xff\xff\xff\xff\x05\x00\x14\x00\x61\x2e"
    "\x6e\x70\x79\x01\x00\x10\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x9b\xec\x17\xea\x1b\x10\xc9\xc8\x50"
    "\xc6\x50\xad\x9e\x92\x5a\x9c\x5c\xa4\x6e\xa5\xa0\x6e\x93\x66\xa2\xae\xa3\xa0\x9e\x96\x5f\x54\x52\x94\x98\x17\x9f\x5f\x94\x92\x0a"
    "\x12\x77\x4b\xcc\x29\x4e\x05\x8a\x17\x67\x24\x16\xa4\x02\xf9\x1a\xc6\x3a\x9a\x3a\x0a\xb5\x0a\x14\x00\x2e\x06\x86\x03\xf6\x0c\x40"
    "\x82\x81\xa1\xc1\x01\x00\x50\x4b\x07\x08\x0b\xc6\xe6\x35\x4f\x00\x00\x00\x00\x00\x00\x00\x8c\x00\x00\x00\x00\x00\x00\x00\x50\x4b"
    "\x03\x04\x2d\x00\x08\x00\x08\x00\x00\x00\x21\x00\x00\x00\x00\x00\xff\xff\xff\xff\xff\xff\xff\xff\x05\x00\x14\x00\x6e\x2e\x6e\x70"
    "\x79\x01\x00\x10\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x9b\xec\x17\xea\x1b\x10\xc9\xc8\x50\xc6\x50"
    "\xad\x9e\x92\x5a\x9c\x5c\xa4\x6e\xa5\xa0\x6e\x93\x69\xa1\xae\xa3\xa0\x9e\x96\x5f\x54\x52\x94\x98\x17\x9f\x5f\x94\x92\x0a\x12\x77"
    "\x4b\xcc\x29\x4e\x05\x8a\x17\x67\x24\x16\xa4\x02\xf9\x1a\x9a\x3a\x0a\xb5\x0a\x14\x01\xae\x9f\xff\x21\x00\x00\x50\x4b\x07\x08\xc8"
    "\xb8\x3c\xe4\x46\x00\x00\x00\x00\x00\x00\x00\x88\x00\x00\x00\x00\x00\x00\x00\x50\x4b\x01\x02\x2d\x03\x2d\x00\x08\x00\x08\x00\x00"
    "\x00\x21\x00\x0b\xc6\xe6\x35\x4f\x00\x00\x00\x8c\x00\x00\x00\x05\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x80\x01\x00\x00\x00"
    "\x00\x61\x2e\x6e\x70\x79\x50\x4b\x01\x02\x2d\x03\x2d\x00\x08\x00\x08\x00\x00\x00\x21\x00\xc8\xb8\x3c\xe4\x46\x00\x00\x00\x88\x00"
    "\x00\x00\x05\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x80\x01\x9e\x00\x00\x00\x6e\x2e\x6e\x70\x79\x50\x4b\x05\x06\x00\x00\x00"
    "\x00\x02\x00\x02\x00\x66\x00\x00\x00\x33\x01\x00\x00\x00\x00";

template <size_t N>
std::string Literal(const char (&bytes)[N]) { return std::string(bytes, N - 1); }

// ---- .npy ------------------------------------------------------------------------------

TEST(ParseNpy, ReadsEachDtypeInCOrder) {
  {
    auto a = ParseNpy(NpyFixture("<f4", false, "(2, 2)", Bytes<float>({1.5f, -2, 3.25f, 4})), "f4");
    ASSERT_TRUE(a.ok()) << a.status();
    EXPECT_EQ(a->dtype, NpyDtype::kFloat32);
    EXPECT_THAT(a->shape, ElementsAre(2, 2));
    EXPECT_THAT(a->ToFloat(), ElementsAre(1.5f, -2.0f, 3.25f, 4.0f));
  }
  {
    auto a = ParseNpy(NpyFixture("<f8", false, "(3,)", Bytes<double>({0.1, -1e300, 2})), "f8");
    ASSERT_TRUE(a.ok()) << a.status();
    EXPECT_EQ(a->dtype, NpyDtype::kFloat64);
    EXPECT_THAT(a->ToDouble(), ElementsAre(0.1, -1e300, 2.0));
  }
  {
    auto a = ParseNpy(NpyFixture("<i4", false, "(1, 3)", Bytes<int32_t>({-7, 0, 2147483647})), "i4");
    ASSERT_TRUE(a.ok()) << a.status();
    EXPECT_EQ(a->dtype, NpyDtype::kInt32);
    EXPECT_THAT(a->ToInt64(), ElementsAre(-7, 0, 2147483647));
  }
  {
    const int64_t big = int64_t{1} << 40;
    auto a = ParseNpy(NpyFixture("<i8", false, "(2,)", Bytes<int64_t>({-1, big})), "i8");
    ASSERT_TRUE(a.ok()) << a.status();
    EXPECT_EQ(a->dtype, NpyDtype::kInt64);
    EXPECT_THAT(a->ToInt64(), ElementsAre(-1, big));
  }
  {
    // SMPL's kintree_table root sentinel.
    auto a = ParseNpy(NpyFixture("<u4", false, "(2,)", Bytes<uint32_t>({4294967295u, 3})), "u4");
    ASSERT_TRUE(a.ok()) << a.status();
    EXPECT_EQ(a->dtype, NpyDtype::kUInt32);
    EXPECT_THAT(a->ToInt64(), ElementsAre(4294967295LL, 3));
  }
  {
    auto a = ParseNpy(NpyFixture("|u1", false, "(2,)", std::string("\x00\xff", 2)), "u1");
    ASSERT_TRUE(a.ok()) << a.status();
    EXPECT_THAT(a->ToInt64(), ElementsAre(0, 255));
    auto b = ParseNpy(NpyFixture("|b1", false, "(2,)", std::string("\x01\x00", 2)), "b1");
    ASSERT_TRUE(b.ok()) << b.status();
    EXPECT_EQ(b->dtype, NpyDtype::kBool);
    EXPECT_THAT(b->ToFloat(), ElementsAre(1.0f, 0.0f));
  }
}

TEST(ParseNpy, ScalarAndEmptyShapes) {
  auto s = ParseNpy(NpyFixture("<f8", false, "()", Bytes<double>({42.0})), "scalar");
  ASSERT_TRUE(s.ok()) << s.status();
  EXPECT_TRUE(s->shape.empty());
  EXPECT_EQ(s->num_elements(), 1);
  EXPECT_THAT(s->ToDouble(), ElementsAre(42.0));
  auto e = ParseNpy(NpyFixture("<f4", false, "(0, 3)", ""), "empty");
  ASSERT_TRUE(e.ok()) << e.status();
  EXPECT_EQ(e->num_elements(), 0);
  // Python 2 writers put 'L' after dimensions.
  auto l = ParseNpy(NpyFixture("<i4", false, "(2L,)", Bytes<int32_t>({1, 2})), "long");
  ASSERT_TRUE(l.ok()) << l.status();
  EXPECT_THAT(l->shape, ElementsAre(2));
}

TEST(ParseNpy, FortranOrderBecomesCOrder) {
  // A = [[1, 2, 3], [4, 5, 6]] stored column by column.
  auto f4 = ParseNpy(NpyFixture("<f4", true, "(2, 3)", Bytes<float>({1, 4, 2, 5, 3, 6})), "f");
  ASSERT_TRUE(f4.ok()) << f4.status();
  EXPECT_THAT(f4->ToFloat(), ElementsAre(1, 2, 3, 4, 5, 6));
  auto i8 = ParseNpy(NpyFixture("<i8", true, "(2, 3)", Bytes<int64_t>({1, 4, 2, 5, 3, 6})), "f");
  ASSERT_TRUE(i8.ok()) << i8.status();
  EXPECT_THAT(i8->ToInt64(), ElementsAre(1, 2, 3, 4, 5, 6));

  // Three dimensions [2, 3, 4]: element (i, j, k) = 100 i + 10 j + k, Fortran offset
  // i + 2 j + 6 k.
  std::vector<double> fortran(24);
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 4; ++k) fortran[i + 2 * j + 6 * k] = 100 * i + 10 * j + k;
  auto f8 = ParseNpy(NpyFixture("<f8", true, "(2, 3, 4)", Bytes(fortran)), "f3");
  ASSERT_TRUE(f8.ok()) << f8.status();
  const std::vector<double> c = f8->ToDouble();
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 4; ++k) EXPECT_EQ(c[(i * 3 + j) * 4 + k], 100 * i + 10 * j + k);

  // A 1-D Fortran array is the same as C.
  auto u4 = ParseNpy(NpyFixture("<u4", true, "(3,)", Bytes<uint32_t>({7, 8, 9})), "f1");
  ASSERT_TRUE(u4.ok()) << u4.status();
  EXPECT_THAT(u4->ToInt64(), ElementsAre(7, 8, 9));
}

TEST(ParseNpy, BigEndianIsSwapped) {
  const std::string be("\x3f\xc0\x00\x00\x40\x00\x00\x00", 8);  // 1.5f, 2.0f big-endian
  auto a = ParseNpy(NpyFixture(">f4", false, "(2,)", be), "be");
  ASSERT_TRUE(a.ok()) << a.status();
  EXPECT_EQ(a->dtype, NpyDtype::kFloat32);
  EXPECT_THAT(a->ToFloat(), ElementsAre(1.5f, 2.0f));
}

TEST(ParseNpy, RejectsBadInput) {
  const std::string good = NpyFixture("<f4", false, "(2,)", Bytes<float>({1, 2}));
  std::string bad_magic = good;
  bad_magic[1] = 'X';
  EXPECT_THAT(ParseNpy(bad_magic, "m.npy").status().message(), HasSubstr("bad magic"));
  EXPECT_EQ(ParseNpy(bad_magic, "m.npy").status().code(), absl::StatusCode::kInvalidArgument);

  absl::Status truncated = ParseNpy(good.substr(0, good.size() - 1), "t.npy").status();
  EXPECT_EQ(truncated.code(), absl::StatusCode::kDataLoss);
  EXPECT_THAT(truncated.message(), HasSubstr("t.npy"));
  EXPECT_THAT(truncated.message(), HasSubstr("truncated"));
  EXPECT_EQ(ParseNpy(good.substr(0, 30), "t.npy").status().code(), absl::StatusCode::kDataLoss);
  EXPECT_EQ(ParseNpy(good + "xx", "long.npy").status().code(), absl::StatusCode::kDataLoss);

  absl::Status bytes_string = ParseNpy(NpyFixture("|S5", false, "(1,)", std::string(5, 'a')), "s").status();
  EXPECT_EQ(bytes_string.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(bytes_string.message(), HasSubstr("'|S5'"));
  absl::Status object = ParseNpy(NpyFixture("|O", false, "(1,)", std::string(8, 'a')), "o").status();
  EXPECT_THAT(object.message(), HasSubstr("pickle"));
  EXPECT_FALSE(ParseNpy(NpyFixture("<f2", false, "(1,)", "ab"), "f2").ok());
  EXPECT_FALSE(ParseNpy(NpyFixture("<f4", false, "(1, x)", "abcd"), "shape").ok());
  EXPECT_FALSE(ParseNpy(NpyFixture("<f4", false, "(99999999999, 99999999999, 99999999999)", ""),
                        "overflow").ok());
  // No data bytes, yet the dimensions before the 0 overflow an element count.
  absl::Status empty_overflow =
      ParseNpy(NpyFixture("|u1", false, "(348512754117604500, 31, 0)", ""), "e.npy").status();
  EXPECT_EQ(empty_overflow.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(empty_overflow.message(), HasSubstr("overflows"));
}

// AMASS stores `gender` as a NumPy unicode scalar: np.array('female') is '<U6', UCS-4.
TEST(ParseNpy, ReadsUnicodeStrings) {
  std::string female;
  for (char c : std::string("female")) female += std::string(1, c) + std::string(3, '\0');
  absl::StatusOr<NpyArray> scalar = ParseNpy(NpyFixture("<U6", false, "()", female), "g.npy");
  ASSERT_TRUE(scalar.ok()) << scalar.status();
  EXPECT_EQ(scalar->dtype, NpyDtype::kUnicode);
  EXPECT_EQ(scalar->ToStrings(), std::vector<std::string>{"female"});
  EXPECT_TRUE(scalar->ToFloat().empty());
  // Shorter elements are NUL-padded; big-endian characters are swapped.
  std::string pair;
  for (char c : std::string("ab")) pair += std::string(3, '\0') + std::string(1, c);
  pair += std::string(3, '\0') + "c" + std::string(4, '\0');
  absl::StatusOr<NpyArray> two = ParseNpy(NpyFixture(">U2", false, "(2,)", pair), "p.npy");
  ASSERT_TRUE(two.ok()) << two.status();
  EXPECT_EQ(two->ToStrings(), (std::vector<std::string>{"ab", "c"}));
  // Round trip through the writer, non-ASCII included.
  const NpyArray made = MakeNpyStringArray({3}, {"male", "neutral", "f\xc3\xa9"});
  absl::StatusOr<NpyArray> back = ParseNpy(FormatNpy(made), "rt.npy");
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(back->string_length, 7);
  EXPECT_EQ(back->ToStrings(), (std::vector<std::string>{"male", "neutral", "f\xc3\xa9"}));
}

TEST(FormatNpy, MatchesNumPyLayoutAndRoundTrips) {
  const NpyArray a = MakeNpyArray<float>({2, 3}, std::vector<float>{1, 2, 3, 4, 5, 6});
  const std::string bytes = FormatNpy(a);
  EXPECT_EQ(bytes, NpyFixture("<f4", false, "(2, 3)", a.data));  // NumPy writes the same
  EXPECT_EQ((bytes.size() - a.data.size()) % 64, 0u);
  auto back = ParseNpy(bytes, "rt");
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(back->shape, a.shape);
  EXPECT_EQ(back->data, a.data);
  EXPECT_EQ(FormatNpy(MakeNpyArray<int32_t>({3}, std::vector<int32_t>{1, 2, 3})),
            NpyFixture("<i4", false, "(3,)", Bytes<int32_t>({1, 2, 3})));
}

// ---- .npz ------------------------------------------------------------------------------

TEST(ParseNpz, ReadsStoredEntries) {
  const std::string zip = StoredZipFixture(
      {{"v.npy", NpyFixture("<f4", false, "(2,)", Bytes<float>({1, 2}))},
       {"f.npy", NpyFixture("<i4", true, "(2, 2)", Bytes<int32_t>({1, 3, 2, 4}))}});
  auto arrays = ParseNpz(zip, "s.npz");
  ASSERT_TRUE(arrays.ok()) << arrays.status();
  ASSERT_EQ(arrays->size(), 2u);
  EXPECT_THAT(arrays->at("v").ToFloat(), ElementsAre(1, 2));
  EXPECT_THAT(arrays->at("f").ToInt64(), ElementsAre(1, 2, 3, 4));
}

TEST(ParseNpz, ReadsDeflatedEntriesAsNumPyWritesThem) {
  auto arrays = ParseNpz(PythonDeflatedNpz(), "py.npz");
  ASSERT_TRUE(arrays.ok()) << arrays.status();
  EXPECT_THAT(arrays->at("a").ToDouble(), ElementsAre(0.5, -1.0));
  EXPECT_THAT(arrays->at("b").shape, ElementsAre(2, 2));
  EXPECT_THAT(arrays->at("b").ToInt64(), ElementsAre(1, -2, 3, int64_t{1} << 40));
}

TEST(ParseNpz, ReadsEntriesWithDataDescriptorsAsNumPyWritesThemToAPipe) {
  for (const std::string& npz :
       {Literal(kPythonStreamedStoredNpz), Literal(kPythonStreamedDeflatedNpz)}) {
    absl::StatusOr<NpzArrays> arrays = ParseNpz(npz, "pipe.npz");
    ASSERT_TRUE(arrays.ok()) << arrays.status();
    ASSERT_EQ(arrays->size(), 2u);
    EXPECT_THAT(arrays->at("a").ToFloat(), ElementsAre(1.5f, -2.0f, 4.0f));
    EXPECT_TRUE(arrays->at("n").shape.empty());
    EXPECT_THAT(arrays->at("n").ToInt64(), ElementsAre(-7));
  }
  // The CRC-32 of a data-descriptor entry is checked too.
  std::string flipped = Literal(kPythonStreamedStoredNpz);
  flipped[flipped.find("\x93NUMPY") + 64] ^= 0x01;  // the first data byte of a.npy
  absl::Status crc = ParseNpz(flipped, "pipe.npz").status();
  EXPECT_EQ(crc.code(), absl::StatusCode::kDataLoss) << crc;
  EXPECT_THAT(crc.message(), HasSubstr("'a.npy'"));
  EXPECT_THAT(crc.message(), HasSubstr("CRC-32"));
}

TEST(ParseNpz, RejectsCorruptArchives) {
  const std::string zip = StoredZipFixture(
      {{"v.npy", NpyFixture("<f4", false, "(2,)", Bytes<float>({1, 2}))}});
  // Flip one data byte (the last byte of the entry, just before the central directory).
  std::string flipped = zip;
  flipped[zip.find("PK\x01\x02") - 1] ^= 0x40;
  absl::Status crc = ParseNpz(flipped, "crc.npz").status();
  EXPECT_EQ(crc.code(), absl::StatusCode::kDataLoss);
  EXPECT_THAT(crc.message(), HasSubstr("crc.npz"));
  EXPECT_THAT(crc.message(), HasSubstr("'v.npy'"));
  EXPECT_THAT(crc.message(), HasSubstr("CRC-32"));

  // Deflated data corrupted in the middle: inflate fails or the CRC does.
  std::string deflated = PythonDeflatedNpz();
  deflated[60] ^= 0x55;
  EXPECT_EQ(ParseNpz(deflated, "d.npz").status().code(), absl::StatusCode::kDataLoss);

  for (size_t keep : {size_t{0}, size_t{10}, zip.size() / 2, zip.size() - 1}) {
    absl::Status s = ParseNpz(zip.substr(0, keep), "cut.npz").status();
    EXPECT_EQ(s.code(), absl::StatusCode::kDataLoss) << keep << ": " << s;
    EXPECT_THAT(s.message(), HasSubstr("cut.npz"));
  }
  // A truncated deflated file whose end record survives: cut the first entry's data.
  std::string python = PythonDeflatedNpz();
  EXPECT_FALSE(ParseNpz(python.substr(0, 100) + python.substr(0x10e), "gap.npz").ok());

  std::string bad_magic = zip;
  bad_magic[0] = 'Q';
  absl::Status magic = ParseNpz(bad_magic, "magic.npz").status();
  EXPECT_EQ(magic.code(), absl::StatusCode::kDataLoss);
  EXPECT_THAT(magic.message(), HasSubstr("signature"));
  EXPECT_EQ(ParseNpz("not a zip file at all, just text", "text.npz").status().code(),
            absl::StatusCode::kDataLoss);

  // A local header that does not match its central-directory record (here its name).
  std::string renamed = zip;
  renamed[30] = 'w';  // the local header's "v.npy"
  absl::Status mismatch = ParseNpz(renamed, "local.npz").status();
  EXPECT_EQ(mismatch.code(), absl::StatusCode::kDataLoss) << mismatch;
  EXPECT_THAT(mismatch.message(), HasSubstr("local.npz"));

  // A central directory that promises more data than the file holds allocates nothing
  // absurd and fails.
  std::string huge = zip;
  const size_t central = zip.find("PK\x01\x02");
  for (size_t field : {size_t{20}, size_t{24}}) {  // compressed and uncompressed size
    const uint32_t big = 0xfffffff0u;
    std::memcpy(&huge[central + field], &big, 4);
  }
  EXPECT_EQ(ParseNpz(huge, "huge.npz").status().code(), absl::StatusCode::kDataLoss);

  // The same entry name twice.
  const std::string entry = NpyFixture("<f4", false, "(1,)", Bytes<float>({1}));
  absl::Status twice = ParseNpz(StoredZipFixture({{"v.npy", entry}, {"v.npy", entry}}), "twice.npz").status();
  EXPECT_EQ(twice.code(), absl::StatusCode::kDataLoss) << twice;
  EXPECT_THAT(twice.message(), HasSubstr("appears twice"));
  // Two entries that are the same array.
  absl::Status same = ParseNpz(StoredZipFixture({{"v.npy", entry}, {"v", entry}}), "same.npz").status();
  EXPECT_EQ(same.code(), absl::StatusCode::kInvalidArgument) << same;
  EXPECT_THAT(same.message(), HasSubstr("array 'v' appears twice"));

  // Compression methods other than stored and deflated (12: bzip2) are refused by name.
  std::string bzip2 = zip;
  bzip2[8] = 12;             // local header method
  bzip2[central + 10] = 12;  // central directory method
  absl::Status method = ParseNpz(bzip2, "bz.npz").status();
  EXPECT_EQ(method.code(), absl::StatusCode::kUnimplemented) << method;
  EXPECT_THAT(method.message(), HasSubstr("'v.npy'"));
  EXPECT_THAT(method.message(), HasSubstr("compression method 12"));

  // A valid zip whose entry is not .npy names the entry.
  absl::Status inner = ParseNpz(StoredZipFixture({{"x.npy", "hello"}}), "in.npz").status();
  EXPECT_THAT(inner.message(), HasSubstr("'x.npy'"));
  EXPECT_THAT(inner.message(), HasSubstr("bad magic"));
}

TEST(WriteNpz, RoundTripsEveryDtypeStoredAndDeflated) {
  NpzArrays arrays;
  arrays["f4"] = MakeNpyArray<float>({2, 2}, std::vector<float>{1.5f, -2, 3, 4});
  arrays["f8"] = MakeNpyArray<double>({3}, std::vector<double>{0.1, 0.2, 0.3});
  arrays["i4"] = MakeNpyArray<int32_t>({1, 2}, std::vector<int32_t>{-1, 5});
  arrays["i8"] = MakeNpyArray<int64_t>({}, std::vector<int64_t>{int64_t{1} << 50});
  arrays["u4"] = MakeNpyArray<uint32_t>({2}, std::vector<uint32_t>{4294967295u, 0});
  arrays["u1"] = MakeNpyArray<uint8_t>({0}, std::vector<uint8_t>{});
  std::vector<float> big(10000);
  for (size_t i = 0; i < big.size(); ++i) big[i] = static_cast<float>(i % 17);
  arrays["big"] = MakeNpyArray<float>({100, 100}, big);

  const std::string dir = ::testing::TempDir() + "/npz_test_" + std::to_string(getpid());
  for (bool compress : {false, true}) {
    const std::string path = dir + (compress ? "/c.npz" : "/s.npz");
    ASSERT_TRUE(WriteNpz(path, arrays, compress).ok());
    auto back = ReadNpz(path);
    ASSERT_TRUE(back.ok()) << back.status();
    ASSERT_EQ(back->size(), arrays.size());
    for (const auto& [name, a] : arrays) {
      const NpyArray& b = back->at(name);
      EXPECT_EQ(b.dtype, a.dtype) << name;
      EXPECT_EQ(b.shape, a.shape) << name;
      EXPECT_EQ(b.data, a.data) << name;
    }
    // The writer is deterministic.
    auto again = FormatNpz(arrays, compress);
    ASSERT_TRUE(again.ok());
    EXPECT_EQ(*again, *ReadFileToString(path));
  }
  EXPECT_LT(std::filesystem::file_size(dir + "/c.npz"), std::filesystem::file_size(dir + "/s.npz"));
  std::filesystem::remove_all(dir);
}

TEST(WriteNpz, EmptyAndManyEntryArchivesRoundTrip) {
  absl::StatusOr<std::string> empty = FormatNpz({}, /*compress=*/true);
  ASSERT_TRUE(empty.ok()) << empty.status();
  EXPECT_EQ(empty->size(), 22u);  // the end-of-central-directory record alone
  absl::StatusOr<NpzArrays> none = ParseNpz(*empty, "empty.npz");
  ASSERT_TRUE(none.ok()) << none.status();
  EXPECT_TRUE(none->empty());

  // More than 65,535 entries need zip64 end records, which are written and read.
  NpzArrays many;
  for (int i = 0; i < 65537; ++i) {
    many[std::to_string(i)] = MakeNpyArray<int32_t>({1}, std::vector<int32_t>{i});
  }
  absl::StatusOr<std::string> bytes = FormatNpz(many, /*compress=*/false);
  ASSERT_TRUE(bytes.ok()) << bytes.status();
  EXPECT_NE(bytes->find("PK\x06\x06"), std::string::npos);  // zip64 end of central directory
  absl::StatusOr<NpzArrays> back = ParseNpz(*bytes, "many.npz");
  ASSERT_TRUE(back.ok()) << back.status();
  ASSERT_EQ(back->size(), many.size());
  EXPECT_THAT(back->at("65536").ToInt64(), ElementsAre(65536));

  EXPECT_EQ(FormatNpz({{"", MakeNpyArray<float>({1}, std::vector<float>{1})}}, false).status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(FormatNpz({{std::string("a\0b", 3), MakeNpyArray<float>({1}, std::vector<float>{1})}}, false)
                .status()
                .code(),
            absl::StatusCode::kInvalidArgument);
}

// numpy.load reads .npz files with Python's zipfile: it must read what smd writes, CRCs
// included.
TEST(WriteNpz, PythonsZipfileReadsIt) {
  if (std::system("python3 -c 'import zipfile' > /dev/null 2>&1") != 0) {
    GTEST_SKIP() << "python3 is not installed";
  }
  NpzArrays arrays;
  arrays["v_template"] = MakeNpyArray<double>({2, 3}, std::vector<double>{1, 2, 3, 4, 5, 6});
  arrays["f"] = MakeNpyArray<int32_t>({1, 3}, std::vector<int32_t>{0, 1, 2});
  const std::string dir = ::testing::TempDir() + "/npz_python_" + std::to_string(getpid());
  for (bool compress : {false, true}) {
    const std::string path = dir + (compress ? "/c.npz" : "/s.npz");
    ASSERT_TRUE(WriteNpz(path, arrays, compress).ok());
    const std::string script =
        "import sys, zipfile\n"
        "z = zipfile.ZipFile(sys.argv[1])\n"
        "assert z.testzip() is None\n"
        "assert z.namelist() == ['f.npy', 'v_template.npy'], z.namelist()\n"
        "want = zipfile.ZIP_DEFLATED if sys.argv[2] == '1' else zipfile.ZIP_STORED\n"
        "assert all(i.compress_type == want for i in z.infolist())\n"
        "assert z.read('f.npy').startswith(b'\\x93NUMPY')\n";
    const std::string script_path = dir + "/check.py";
    std::ofstream(script_path) << script;
    EXPECT_EQ(std::system(("python3 " + script_path + " " + path + " " + (compress ? "1" : "0")).c_str()), 0)
        << path;
  }
  std::filesystem::remove_all(dir);
}

TEST(ReadNpz, MissingFileIsNotFound) {
  EXPECT_EQ(ReadNpz("/nonexistent/dir/x.npz").status().code(), absl::StatusCode::kNotFound);
}

}  // namespace
}  // namespace smd
