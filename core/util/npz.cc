#include "core/util/npz.h"

#include <zip.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <limits>
#include <memory>
#include <set>
#include <type_traits>

#include "absl/strings/escaping.h"
#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "core/util/checksum.h"
#include "core/util/file_util.h"
#include "core/util/status_macros.h"

namespace smd {
namespace {

// The .npy format (numpy/lib/format.py, NEP 1): "\x93NUMPY", major and minor version
// bytes, a little-endian header length (u16 for 1.0, u32 for 2.0/3.0), then an ASCII
// (3.0: UTF-8) Python dict literal {'descr': ..., 'fortran_order': ..., 'shape': (...), }
// padded with spaces and a final '\n'.
constexpr char kMagic[] = "\x93NUMPY";
constexpr size_t kMagicSize = 6;
constexpr size_t kAlignment = 64;

struct Header {
  std::string descr;
  bool fortran_order = false;
  bool has_descr = false, has_order = false, has_shape = false;
  std::vector<int64_t> shape;
};

// A recursive-descent reader for the small subset of Python literals NumPy writes: a dict
// of string keys whose values are strings, True/False, or tuples of integers. A list value
// (structured dtypes) is reported as such so the caller can refuse it by name.
class HeaderParser {
 public:
  HeaderParser(absl::string_view text, absl::string_view source)
      : text_(text), source_(source) {}

  absl::StatusOr<Header> Parse() {
    Header h;
    SkipSpace();
    SMD_RETURN_IF_ERROR(Expect('{'));
    while (true) {
      SkipSpace();
      if (Peek() == '}') break;
      SMD_ASSIGN_OR_RETURN(std::string key, ParseString());
      SkipSpace();
      SMD_RETURN_IF_ERROR(Expect(':'));
      SkipSpace();
      if (key == "descr") {
        if (Peek() == '[') {
          return absl::InvalidArgumentError(absl::StrCat(
              source_, ": structured dtypes (a descr list) are not supported"));
        }
        SMD_ASSIGN_OR_RETURN(h.descr, ParseString());
        h.has_descr = true;
      } else if (key == "fortran_order") {
        SMD_ASSIGN_OR_RETURN(h.fortran_order, ParseBool());
        h.has_order = true;
      } else if (key == "shape") {
        SMD_ASSIGN_OR_RETURN(h.shape, ParseShape());
        h.has_shape = true;
      } else {
        return Error(absl::StrCat("unexpected header key '", key, "'"));
      }
      SkipSpace();
      if (Peek() == ',') {
        ++pos_;
        continue;
      }
      SkipSpace();
      if (Peek() != '}') return Error("expected ',' or '}'");
    }
    if (!h.has_descr || !h.has_order || !h.has_shape) {
      return Error("header lacks 'descr', 'fortran_order' or 'shape'");
    }
    return h;
  }

 private:
  char Peek() const { return pos_ < text_.size() ? text_[pos_] : '\0'; }
  void SkipSpace() {
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
  }
  absl::Status Error(absl::string_view what) const {
    return absl::InvalidArgumentError(absl::StrCat(source_, ": malformed .npy header at byte ",
                                                   pos_, ": ", what, " in \"", text_, "\""));
  }
  absl::Status Expect(char c) {
    if (Peek() != c) return Error(absl::StrCat("expected '", std::string(1, c), "'"));
    ++pos_;
    return absl::OkStatus();
  }
  absl::StatusOr<std::string> ParseString() {
    const char quote = Peek();
    if (quote != '\'' && quote != '"') return Error("expected a string");
    const size_t end = text_.find(quote, pos_ + 1);
    if (end == absl::string_view::npos) return Error("unterminated string");
    std::string s(text_.substr(pos_ + 1, end - pos_ - 1));
    pos_ = end + 1;
    return s;
  }
  absl::StatusOr<bool> ParseBool() {
    if (text_.substr(pos_, 4) == "True") {
      pos_ += 4;
      return true;
    }
    if (text_.substr(pos_, 5) == "False") {
      pos_ += 5;
      return false;
    }
    return Error("expected True or False");
  }
  absl::StatusOr<std::vector<int64_t>> ParseShape() {
    std::vector<int64_t> shape;
    SMD_RETURN_IF_ERROR(Expect('('));
    while (true) {
      SkipSpace();
      if (Peek() == ')') break;
      if (!std::isdigit(static_cast<unsigned char>(Peek()))) return Error("expected a dimension");
      int64_t v = 0;
      while (std::isdigit(static_cast<unsigned char>(Peek()))) {
        if (v > (std::numeric_limits<int64_t>::max() - 9) / 10) return Error("dimension overflows");
        v = v * 10 + (text_[pos_++] - '0');
      }
      if (Peek() == 'L') ++pos_;  // Python 2 long literal, e.g. (6890L, 3L)
      shape.push_back(v);
      SkipSpace();
      if (Peek() == ',') {
        ++pos_;
        continue;
      }
      SkipSpace();
      if (Peek() != ')') return Error("expected ',' or ')' in shape");
    }
    ++pos_;
    return shape;
  }

  absl::string_view text_;
  absl::string_view source_;
  size_t pos_ = 0;
};

// Maps a descriptor to a dtype; *swap is set for big-endian multi-byte types.
absl::StatusOr<NpyDtype> DtypeFromDescr(const std::string& descr, bool* swap,
                                        int* string_length, absl::string_view source) {
  *swap = false;
  *string_length = 0;
  // '<U7': 7 UCS-4 characters per element.
  if (descr.size() >= 3 && (descr[0] == '<' || descr[0] == '>' || descr[0] == '=') &&
      descr[1] == 'U') {
    int64_t length = 0;
    if (absl::SimpleAtoi(absl::string_view(descr).substr(2), &length) && length > 0 &&
        length < (1 << 20)) {
      *swap = descr[0] == '>';
      *string_length = static_cast<int>(length);
      return NpyDtype::kUnicode;
    }
  }
  if (descr.size() >= 2) {
    const char order = descr[0];
    const std::string kind = descr.substr(1);
    // '|' (not applicable) and '=' (native: little-endian on every smd host) and '<'.
    const bool little = order == '<' || order == '|' || order == '=';
    const bool big = order == '>';
    if (little || big) {
      NpyDtype dtype;
      bool known = true;
      if (kind == "f4") dtype = NpyDtype::kFloat32;
      else if (kind == "f8") dtype = NpyDtype::kFloat64;
      else if (kind == "i4") dtype = NpyDtype::kInt32;
      else if (kind == "i8") dtype = NpyDtype::kInt64;
      else if (kind == "u4") dtype = NpyDtype::kUInt32;
      else if (kind == "u1") dtype = NpyDtype::kUInt8;
      else if (kind == "b1") dtype = NpyDtype::kBool;
      else known = false;
      if (known) {
        *swap = big && NpyItemSize(dtype) > 1;
        return dtype;
      }
    }
  }
  std::string hint;
  if (absl::StrContains(descr, "O")) {
    hint = " (object arrays are Python pickles; convert the model with numpy first)";
  } else if (absl::StrContains(descr, "S")) {
    hint = " (byte-string arrays are not supported; unicode '<U' arrays are)";
  }
  return absl::InvalidArgumentError(absl::StrCat(
      source, ": unsupported dtype '", descr,
      "'; supported: <f4 <f8 <i4 <i8 <u4 |u1 |b1 <U (and their big-endian forms)", hint));
}

// Reorders `n` elements of `item` bytes from Fortran order (first index fastest) to C
// order (last index fastest) for `shape`.
std::string FortranToC(const std::string& data, const std::vector<int64_t>& shape, size_t item) {
  const int nd = static_cast<int>(shape.size());
  if (nd < 2) return data;
  int64_t n = 1;
  for (int64_t d : shape) n *= d;
  std::string out(data.size(), '\0');
  if (n == 0) return out;
  std::vector<int64_t> fstride(nd);  // element strides of the Fortran layout
  int64_t s = 1;
  for (int d = 0; d < nd; ++d) {
    fstride[d] = s;
    s *= shape[d];
  }
  std::vector<int64_t> index(nd, 0);  // C-order counter
  int64_t src = 0;
  for (int64_t dst = 0; dst < n; ++dst) {
    std::memcpy(&out[dst * item], &data[src * item], item);
    for (int d = nd - 1; d >= 0; --d) {
      if (++index[d] < shape[d]) {
        src += fstride[d];
        break;
      }
      src -= fstride[d] * (shape[d] - 1);
      index[d] = 0;
    }
  }
  return out;
}

// static_cast, except that a floating value outside an integer type's range (where
// static_cast is undefined) saturates at its limits and NaN becomes 0.
template <typename Out, typename In>
Out ConvertValue(In v) {
  if constexpr (std::is_integral_v<Out> && std::is_floating_point_v<In>) {
    if (std::isnan(v)) return 0;
    // 2^63 as a double: the first value past int64's maximum.
    if (v >= static_cast<In>(std::numeric_limits<Out>::max())) return std::numeric_limits<Out>::max();
    if (v <= static_cast<In>(std::numeric_limits<Out>::min())) return std::numeric_limits<Out>::min();
  }
  return static_cast<Out>(v);
}

template <typename Out>
std::vector<Out> Convert(const NpyArray& a) {
  const int64_t n = a.num_elements();
  std::vector<Out> out(n);
  auto fill = [&](auto tag) {
    using In = decltype(tag);
    for (int64_t i = 0; i < n; ++i) {
      In v;
      std::memcpy(&v, a.data.data() + i * sizeof(In), sizeof(In));
      out[i] = ConvertValue<Out>(v);
    }
  };
  switch (a.dtype) {
    case NpyDtype::kFloat32: fill(float{}); break;
    case NpyDtype::kFloat64: fill(double{}); break;
    case NpyDtype::kInt32: fill(int32_t{}); break;
    case NpyDtype::kInt64: fill(int64_t{}); break;
    case NpyDtype::kUInt32: fill(uint32_t{}); break;
    case NpyDtype::kUInt8: fill(uint8_t{}); break;
    case NpyDtype::kBool:
      for (int64_t i = 0; i < n; ++i) out[i] = static_cast<Out>(a.data[i] != 0);
      break;
    case NpyDtype::kUnicode:
      return {};  // strings have no numeric value
  }
  return out;
}

// ---- The ZIP container, through libzip ----------------------------------------------------

// The end-of-central-directory record of an archive with no entries (PKWARE APPNOTE
// 4.3.16: signature, then zeros): the smallest zip archive there is.
constexpr absl::string_view kEmptyZip("PK\x05\x06\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0", 22);
// rw-r--r--, in the high half of the external attributes as Unix zip tools write it.
constexpr uint32_t kUnixFileMode = 0100644;
// Deflate expands at most about 1032:1 (258-byte matches in 2-bit codes): the most an
// entry's data can honestly inflate to, used to bound what is reserved up front.
constexpr uint64_t kMaxDeflateRatio = 1032;

struct ZipArchiveDiscard {
  void operator()(zip_t* archive) const { zip_discard(archive); }
};
struct ZipSourceFree {
  void operator()(zip_source_t* source) const { zip_source_free(source); }
};
struct ZipFileClose {
  void operator()(zip_file_t* file) const { zip_fclose(file); }
};
using ZipArchivePtr = std::unique_ptr<zip_t, ZipArchiveDiscard>;
using ZipSourcePtr = std::unique_ptr<zip_source_t, ZipSourceFree>;  // one reference
using ZipFilePtr = std::unique_ptr<zip_file_t, ZipFileClose>;

// A zip_error_t that is initialised and finalised. Not copyable.
class ZipError {
 public:
  ZipError() { zip_error_init(&error_); }
  ~ZipError() { zip_error_fini(&error_); }
  ZipError(const ZipError&) = delete;
  ZipError& operator=(const ZipError&) = delete;
  zip_error_t* get() { return &error_; }

 private:
  zip_error_t error_;
};

// 1980-01-01 00:00 local time, which libzip stores as the MS-DOS date and time of that
// name (the earliest representable): every entry gets it, so equal arrays give equal bytes.
time_t DosEpoch() {
  std::tm tm{};
  tm.tm_year = 80;
  tm.tm_mon = 0;
  tm.tm_mday = 1;
  tm.tm_isdst = -1;
  return std::mktime(&tm);
}

absl::Status TooShortForZip(uint64_t size, absl::string_view source) {
  return absl::DataLossError(
      absl::StrCat(source, ": ", size, " bytes is too short for a zip archive"));
}

// `where` and what libzip's `error` means for an archive: DATA_LOSS (or `fallback`) for
// a damaged archive, UNIMPLEMENTED for features smd refuses, the errno's code for files.
absl::Status ArchiveStatus(zip_error_t* error, absl::string_view where,
                           absl::StatusCode fallback = absl::StatusCode::kDataLoss) {
  const int code = zip_error_code_zip(error);
  const std::string detail = absl::StrCat(" (libzip: ", zip_error_strerror(error), ")");
  switch (code) {
    case ZIP_ER_NOZIP:
      return absl::DataLossError(absl::StrCat(
          where, ": not a zip archive (no end-of-central-directory record or a bad local "
                 "header signature; bad magic or truncated file)", detail));
    case ZIP_ER_INCONS:
      return absl::DataLossError(absl::StrCat(
          where, ": inconsistent zip archive (the central directory and the local headers "
                 "disagree, or data lies outside the file); truncated or corrupt", detail));
    case ZIP_ER_EXISTS:  // ZIP_CHECKCONS refuses a name that appears twice
      return absl::DataLossError(
          absl::StrCat(where, ": an entry name appears twice", detail));
    case ZIP_ER_MULTIDISK:
      return absl::UnimplementedError(
          absl::StrCat(where, ": multi-disk zip archives are not supported", detail));
    case ZIP_ER_COMPNOTSUPP:
    case ZIP_ER_ENCRNOTSUPP:
    case ZIP_ER_OPNOTSUPP:
      return absl::UnimplementedError(absl::StrCat(where, ": not supported", detail));
    case ZIP_ER_MEMORY:
      return absl::ResourceExhaustedError(absl::StrCat(where, ": out of memory", detail));
    default:
      break;
  }
  if (zip_error_system_type(error) == ZIP_ET_SYS) {
    const int err = zip_error_code_system(error);
    const std::string message = absl::StrCat(where, ": ", std::strerror(err), detail);
    if (err == ENOENT) return absl::NotFoundError(message);
    if (err == EACCES || err == EPERM) return absl::PermissionDeniedError(message);
    return absl::InternalError(message);
  }
  return absl::Status(fallback, absl::StrCat(where, ":", detail));
}

// The same for an error while reading one entry's data; `partial` is what was read before
// it (all of it when the CRC-32 check at the end fails).
absl::Status EntryStatus(zip_error_t* error, const zip_stat_t& stat, const std::string& partial,
                         absl::string_view where) {
  switch (zip_error_code_zip(error)) {
    case ZIP_ER_CRC: {
      const uint32_t crc = Crc32(partial.data(), partial.size());
      return absl::DataLossError(absl::StrCat(where, ": CRC-32 mismatch (stored ",
                                              absl::Hex(stat.crc), ", computed ", absl::Hex(crc),
                                              "); the file is corrupt"));
    }
    case ZIP_ER_ZLIB:
    case ZIP_ER_COMPRESSED_DATA:
      return absl::DataLossError(absl::StrCat(where, ": deflate data is corrupt or truncated",
                                              " (libzip: ", zip_error_strerror(error), ")"));
    case ZIP_ER_EOF:
    case ZIP_ER_READ:
    case ZIP_ER_INCONS:
      return absl::DataLossError(absl::StrCat(where, ": data (", stat.comp_size,
                                              " bytes) runs past the end; truncated file",
                                              " (libzip: ", zip_error_strerror(error), ")"));
    default:
      return ArchiveStatus(error, where);
  }
}

// Entry `index` of `archive` uncompressed, its size and CRC-32 checked. `archive_size`
// (bytes) bounds what a corrupt directory can make it reserve.
absl::StatusOr<std::string> ReadEntry(zip_t* archive, zip_uint64_t index, const zip_stat_t& stat,
                                      uint64_t archive_size, absl::string_view where) {
  if ((stat.valid & ZIP_STAT_ENCRYPTION_METHOD) && stat.encryption_method != ZIP_EM_NONE) {
    return absl::UnimplementedError(absl::StrCat(where, ": encrypted entries are not supported"));
  }
  if (stat.comp_method != ZIP_CM_STORE && stat.comp_method != ZIP_CM_DEFLATE) {
    return absl::UnimplementedError(absl::StrCat(where, ": compression method ", stat.comp_method,
                                                 " is not supported (only stored and deflated)"));
  }
  if (stat.comp_method == ZIP_CM_STORE && stat.comp_size != stat.size) {
    return absl::DataLossError(absl::StrCat(where, ": stored entry has compressed size ",
                                            stat.comp_size, " but size ", stat.size));
  }
  ZipFilePtr file(zip_fopen_index(archive, index, 0));
  if (file == nullptr) return EntryStatus(zip_get_error(archive), stat, "", where);

  const uint64_t ratio = stat.comp_method == ZIP_CM_STORE ? 1 : kMaxDeflateRatio;
  const uint64_t plausible = std::min(stat.comp_size, archive_size) * ratio + 1024;
  std::string data;
  data.reserve(std::min(stat.size, plausible));
  constexpr uint64_t kChunk = uint64_t{1} << 20;
  while (true) {
    const uint64_t have = data.size();  // <= stat.size, checked below
    const uint64_t left = stat.size - have;
    // Ask for one byte more than the directory promises, to catch data that runs longer.
    const uint64_t want = left >= kChunk ? kChunk : left + 1;
    data.resize(have + want);
    const zip_int64_t n = zip_fread(file.get(), data.data() + have, want);
    if (n < 0) {
      data.resize(have);
      return EntryStatus(zip_file_get_error(file.get()), stat, data, where);
    }
    data.resize(have + static_cast<uint64_t>(n));
    if (data.size() > stat.size) {
      return absl::DataLossError(absl::StrCat(where, ": data is longer than the ", stat.size,
                                              " bytes the central directory says"));
    }
    if (n == 0) break;
  }
  if (data.size() != stat.size) {
    return absl::DataLossError(absl::StrCat(where, ": inflated to ", data.size(),
                                            " bytes, the central directory says ", stat.size));
  }
  return data;
}

// Every entry of the archive read from `zip_source` (`archive_size` bytes) parsed as .npy.
absl::StatusOr<NpzArrays> ParseArchive(ZipSourcePtr zip_source, uint64_t archive_size,
                                       absl::string_view source) {
  ZipError error;
  // ZIP_CHECKCONS compares every local header with its central-directory record
  // (signature, name, method, sizes, offsets inside the file) when opening; the central
  // directory's sizes win, so NumPy's zip64 placeholders and data descriptors are fine.
  ZipArchivePtr archive(
      zip_open_from_source(zip_source.get(), ZIP_RDONLY | ZIP_CHECKCONS, error.get()));
  if (archive == nullptr) return ArchiveStatus(error.get(), source);  // source still ours
  zip_source.release();  // the archive owns it now
  const zip_int64_t count = zip_get_num_entries(archive.get(), 0);
  NpzArrays arrays;
  std::set<std::string> names;
  for (zip_int64_t i = 0; i < count; ++i) {
    const auto index = static_cast<zip_uint64_t>(i);
    zip_stat_t stat;
    zip_stat_init(&stat);
    constexpr zip_uint64_t kNeeded =
        ZIP_STAT_NAME | ZIP_STAT_SIZE | ZIP_STAT_COMP_SIZE | ZIP_STAT_COMP_METHOD | ZIP_STAT_CRC;
    if (zip_stat_index(archive.get(), index, ZIP_FL_ENC_RAW, &stat) != 0 ||
        (stat.valid & kNeeded) != kNeeded || stat.name == nullptr) {
      return ArchiveStatus(zip_get_error(archive.get()),
                           absl::StrCat(source, ": central directory entry ", i));
    }
    const std::string entry_name = stat.name;  // raw bytes, as stored
    if (!entry_name.empty() && entry_name.back() == '/') continue;  // a directory
    const std::string where = absl::StrCat(source, ": entry '", entry_name, "'");
    if (!names.insert(entry_name).second) {
      return absl::DataLossError(absl::StrCat(where, ": appears twice"));
    }
    // One entry's bytes at a time: model files are ~100 MB, do not hold two copies.
    SMD_ASSIGN_OR_RETURN(std::string data,
                         ReadEntry(archive.get(), index, stat, archive_size, where));
    SMD_ASSIGN_OR_RETURN(NpyArray array, ParseNpy(data, where));
    std::string name = entry_name;
    if (absl::EndsWith(name, ".npy")) name.resize(name.size() - 4);
    if (!arrays.emplace(name, std::move(array)).second) {
      return absl::InvalidArgumentError(
          absl::StrCat(source, ": array '", name, "' appears twice"));
    }
  }
  return arrays;
}

}  // namespace

size_t NpyItemSize(NpyDtype dtype) {
  switch (dtype) {
    case NpyDtype::kFloat64:
    case NpyDtype::kInt64:
      return 8;
    case NpyDtype::kFloat32:
    case NpyDtype::kInt32:
    case NpyDtype::kUInt32:
    case NpyDtype::kUnicode:
      return 4;
    case NpyDtype::kUInt8:
    case NpyDtype::kBool:
      return 1;
  }
  return 1;
}

absl::string_view NpyDescr(NpyDtype dtype) {
  switch (dtype) {
    case NpyDtype::kFloat32: return "<f4";
    case NpyDtype::kFloat64: return "<f8";
    case NpyDtype::kInt32: return "<i4";
    case NpyDtype::kInt64: return "<i8";
    case NpyDtype::kUInt32: return "<u4";
    case NpyDtype::kUInt8: return "|u1";
    case NpyDtype::kBool: return "|b1";
    case NpyDtype::kUnicode: return "<U";
  }
  return "?";
}

size_t NpyArray::item_size() const {
  return dtype == NpyDtype::kUnicode ? NpyItemSize(dtype) * static_cast<size_t>(string_length)
                                     : NpyItemSize(dtype);
}

std::vector<std::string> NpyArray::ToStrings() const {
  if (dtype != NpyDtype::kUnicode) return {};
  std::vector<std::string> out;
  const int64_t n = num_elements();
  for (int64_t i = 0; i < n; ++i) {
    std::string text;
    for (int c = 0; c < string_length; ++c) {
      uint32_t cp;
      std::memcpy(&cp, data.data() + (i * string_length + c) * 4, 4);
      if (cp == 0) break;  // NumPy pads with NULs
      // UTF-8 encoding of one code point.
      if (cp < 0x80) {
        text += static_cast<char>(cp);
      } else if (cp < 0x800) {
        text += static_cast<char>(0xC0 | (cp >> 6));
        text += static_cast<char>(0x80 | (cp & 0x3F));
      } else if (cp < 0x10000) {
        text += static_cast<char>(0xE0 | (cp >> 12));
        text += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
        text += static_cast<char>(0x80 | (cp & 0x3F));
      } else {
        text += static_cast<char>(0xF0 | (cp >> 18));
        text += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
        text += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
        text += static_cast<char>(0x80 | (cp & 0x3F));
      }
    }
    out.push_back(std::move(text));
  }
  return out;
}

NpyArray MakeNpyStringArray(std::vector<int64_t> shape, const std::vector<std::string>& values) {
  // Decode UTF-8 to code points; the longest string sets the element length.
  std::vector<std::vector<uint32_t>> decoded;
  size_t longest = 1;
  for (const std::string& value : values) {
    std::vector<uint32_t> cps;
    for (size_t i = 0; i < value.size();) {
      const auto b = static_cast<unsigned char>(value[i]);
      const int extra = b < 0x80 ? 0 : b < 0xE0 ? 1 : b < 0xF0 ? 2 : 3;
      uint32_t cp = extra == 0 ? b : b & (0x3F >> extra);
      for (int k = 1; k <= extra && i + k < value.size(); ++k) {
        cp = (cp << 6) | (static_cast<unsigned char>(value[i + k]) & 0x3F);
      }
      cps.push_back(cp);
      i += 1 + extra;
    }
    longest = std::max(longest, cps.size());
    decoded.push_back(std::move(cps));
  }
  NpyArray a;
  a.dtype = NpyDtype::kUnicode;
  a.shape = std::move(shape);
  a.string_length = static_cast<int>(longest);
  a.data.assign(decoded.size() * longest * 4, '\0');
  for (size_t i = 0; i < decoded.size(); ++i) {
    std::memcpy(a.data.data() + i * longest * 4, decoded[i].data(), decoded[i].size() * 4);
  }
  return a;
}

int64_t NpyArray::num_elements() const {
  int64_t n = 1;
  for (int64_t d : shape) n *= d;
  return n;
}

std::vector<float> NpyArray::ToFloat() const { return Convert<float>(*this); }
std::vector<double> NpyArray::ToDouble() const { return Convert<double>(*this); }
std::vector<int64_t> NpyArray::ToInt64() const { return Convert<int64_t>(*this); }

absl::StatusOr<NpyArray> ParseNpy(absl::string_view bytes, absl::string_view source) {
  if (bytes.size() < kMagicSize + 4 || bytes.substr(0, kMagicSize) != absl::string_view(kMagic, kMagicSize)) {
    return absl::InvalidArgumentError(
        absl::StrCat(source, ": not a .npy array (bad magic; expected \\x93NUMPY)"));
  }
  const uint8_t major = static_cast<uint8_t>(bytes[6]);
  size_t header_size = 0;
  size_t prefix = 0;
  if (major == 1) {
    uint16_t len;
    std::memcpy(&len, bytes.data() + 8, 2);
    header_size = len;
    prefix = 10;
  } else if (major == 2 || major == 3) {
    if (bytes.size() < 12) {
      return absl::DataLossError(absl::StrCat(source, ": truncated .npy header"));
    }
    uint32_t len;
    std::memcpy(&len, bytes.data() + 8, 4);
    header_size = len;
    prefix = 12;
  } else {
    return absl::InvalidArgumentError(
        absl::StrCat(source, ": unsupported .npy format version ", major, ".",
                     static_cast<int>(static_cast<uint8_t>(bytes[7]))));
  }
  if (header_size > bytes.size() - prefix) {
    return absl::DataLossError(absl::StrCat(source, ": truncated .npy header (", header_size,
                                            " bytes declared, ", bytes.size() - prefix,
                                            " present)"));
  }
  HeaderParser parser(bytes.substr(prefix, header_size), source);
  SMD_ASSIGN_OR_RETURN(Header header, parser.Parse());
  bool swap = false;
  int string_length = 0;
  SMD_ASSIGN_OR_RETURN(NpyDtype dtype,
                       DtypeFromDescr(header.descr, &swap, &string_length, source));

  NpyArray array;
  array.dtype = dtype;
  array.shape = header.shape;
  array.string_length = string_length;
  const size_t item = array.item_size();
  // Byte order applies per scalar: per character for strings.
  const size_t swap_unit = NpyItemSize(dtype);
  // Guard the size product: a corrupt header must not overflow into a small number. The
  // bound is int64's, dimension by dimension in order, so that num_elements() (an int64
  // product in the same order) cannot overflow either: (2^62, 31, 0) holds no bytes, but
  // its first two dimensions alone overflow.
  const uint64_t kMaxBytes = static_cast<uint64_t>(std::numeric_limits<int64_t>::max());
  uint64_t expected = item;
  for (int64_t d : header.shape) {
    if (d != 0 && expected > kMaxBytes / static_cast<uint64_t>(d)) {
      return absl::InvalidArgumentError(
          absl::StrCat(source, ": shape (", absl::StrJoin(header.shape, ", "), ") overflows"));
    }
    expected *= static_cast<uint64_t>(d);
  }
  const size_t present = bytes.size() - prefix - header_size;
  if (present != expected) {
    return absl::DataLossError(absl::StrCat(
        source, ": shape (", absl::StrJoin(header.shape, ", "), ") of ", header.descr,
        " needs ", expected, " data bytes but ", present, " are present",
        present < expected ? " (truncated)" : ""));
  }
  array.data.assign(bytes.data() + prefix + header_size, present);
  if (swap) {
    for (size_t i = 0; i < array.data.size(); i += swap_unit) {
      std::reverse(array.data.begin() + i, array.data.begin() + i + swap_unit);
    }
  }
  if (header.fortran_order) array.data = FortranToC(array.data, array.shape, item);
  return array;
}

std::string FormatNpy(const NpyArray& array) {
  std::string shape = "(";
  for (size_t i = 0; i < array.shape.size(); ++i) {
    absl::StrAppend(&shape, array.shape[i], i + 1 < array.shape.size() || i == 0 ? "," : "");
    if (i + 1 < array.shape.size()) shape += " ";
  }
  shape += ")";
  const std::string descr =
      array.dtype == NpyDtype::kUnicode
          ? absl::StrCat(NpyDescr(array.dtype), array.string_length)
          : std::string(NpyDescr(array.dtype));
  std::string dict = absl::StrCat("{'descr': '", descr,
                                  "', 'fortran_order': False, 'shape': ", shape, ", }");
  // Pad with spaces and end with '\n' so that magic + version + length + header is a
  // multiple of 64 bytes (NumPy aligns the data for memory mapping).
  size_t prefix = 10;
  size_t total = prefix + dict.size() + 1;
  if (total + (kAlignment - total % kAlignment) % kAlignment - prefix > 0xffff) prefix = 12;
  total = prefix + dict.size() + 1;
  dict.append((kAlignment - total % kAlignment) % kAlignment, ' ');
  dict += '\n';
  std::string out(kMagic, kMagicSize);
  if (prefix == 10) {
    out += '\x01';
    out += '\x00';
    const auto len = static_cast<uint16_t>(dict.size());
    out.append(reinterpret_cast<const char*>(&len), 2);
  } else {
    out += '\x02';
    out += '\x00';
    const auto len = static_cast<uint32_t>(dict.size());
    out.append(reinterpret_cast<const char*>(&len), 4);
  }
  out += dict;
  out += array.data;
  return out;
}

absl::StatusOr<NpzArrays> ParseNpz(absl::string_view bytes, absl::string_view source) {
  if (bytes.size() < kEmptyZip.size()) return TooShortForZip(bytes.size(), source);
  ZipError error;
  // Borrows `bytes` (freep = 0): the archive is discarded before this function returns.
  ZipSourcePtr zip_source(zip_source_buffer_create(bytes.data(), bytes.size(), /*freep=*/0,
                                                   error.get()));
  if (zip_source == nullptr) return ArchiveStatus(error.get(), source);
  return ParseArchive(std::move(zip_source), bytes.size(), source);
}

absl::StatusOr<NpzArrays> ReadNpz(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    // Missing, a directory, a pipe or a device: ReadFileToString says which, or reads the
    // bytes (libzip needs a file it can seek in).
    SMD_ASSIGN_OR_RETURN(std::string bytes, ReadFileToString(path));
    return ParseNpz(bytes, path);
  }
  const uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) return absl::InternalError(absl::StrCat(path, ": cannot stat: ", ec.message()));
  if (size < kEmptyZip.size()) return TooShortForZip(size, path);
  // libzip reads the file itself: a 100 MB model is never held whole in memory, only
  // the entry being parsed.
  ZipError error;
  ZipSourcePtr zip_source(zip_source_file_create(path.c_str(), /*start=*/0, /*len=*/-1,
                                                 error.get()));
  if (zip_source == nullptr) return ArchiveStatus(error.get(), path);
  return ParseArchive(std::move(zip_source), size, path);
}

absl::StatusOr<std::string> FormatNpz(const NpzArrays& arrays, bool compress) {
  // libzip removes an archive that would have no entries instead of writing one, so the
  // empty archive (the end record alone, as numpy.savez() writes it) is returned as is.
  if (arrays.empty()) return std::string(kEmptyZip);
  for (const auto& [name, array] : arrays) {
    if (name.empty()) return absl::InvalidArgumentError("npz: an array has an empty name");
    // Entry names are C strings for libzip and at most 65,535 bytes in a zip header.
    if (name.find('\0') != std::string::npos || name.size() + 4 > 0xffff) {
      return absl::InvalidArgumentError(absl::StrCat(
          "npz: array name '", absl::CHexEscape(name.substr(0, 64)),
          "' must have no NUL byte and at most 65,531 bytes"));
    }
  }
  ZipError error;
  ZipSourcePtr output(zip_source_buffer_create(nullptr, 0, /*freep=*/0, error.get()));
  if (output == nullptr) return ArchiveStatus(error.get(), "npz", absl::StatusCode::kInternal);
  ZipArchivePtr archive(zip_open_from_source(output.get(), ZIP_TRUNCATE, error.get()));
  if (archive == nullptr) return ArchiveStatus(error.get(), "npz", absl::StatusCode::kInternal);
  // The archive holds one reference to `output` now; ours keeps the bytes after zip_close.
  zip_source_keep(output.get());

  // libzip reads the entries' bytes at zip_close: they live here until then (sized once,
  // so no string moves under libzip's pointers).
  std::vector<std::string> npy(arrays.size());
  size_t i = 0;
  for (const auto& [name, array] : arrays) {
    npy[i] = FormatNpy(array);
    const std::string entry = absl::StrCat(name, ".npy");
    const std::string where = absl::StrCat("npz: entry '", entry, "'");
    zip_source_t* data = zip_source_buffer(archive.get(), npy[i].data(), npy[i].size(), 0);
    if (data == nullptr) {
      return ArchiveStatus(zip_get_error(archive.get()), where, absl::StatusCode::kInternal);
    }
    const zip_int64_t index = zip_file_add(archive.get(), entry.c_str(), data, ZIP_FL_ENC_GUESS);
    if (index < 0) {
      zip_source_free(data);  // not taken over on failure
      return ArchiveStatus(zip_get_error(archive.get()), where, absl::StatusCode::kInternal);
    }
    const auto u = static_cast<zip_uint64_t>(index);
    // Level 6 is zlib's default, as numpy.savez_compressed (Python's zipfile) uses.
    if (zip_set_file_compression(archive.get(), u, compress ? ZIP_CM_DEFLATE : ZIP_CM_STORE,
                                 compress ? 6 : 0) != 0 ||
        zip_file_set_mtime(archive.get(), u, DosEpoch(), 0) != 0 ||
        zip_file_set_external_attributes(archive.get(), u, 0, ZIP_OPSYS_UNIX,
                                         kUnixFileMode << 16) != 0) {
      return ArchiveStatus(zip_get_error(archive.get()), where, absl::StatusCode::kInternal);
    }
    ++i;
  }
  if (zip_close(archive.get()) != 0) {
    return ArchiveStatus(zip_get_error(archive.get()), "npz", absl::StatusCode::kInternal);
  }
  archive.release();  // zip_close freed it

  zip_stat_t stat;
  zip_stat_init(&stat);
  if (zip_source_stat(output.get(), &stat) != 0 || (stat.valid & ZIP_STAT_SIZE) == 0 ||
      zip_source_open(output.get()) != 0) {
    return ArchiveStatus(zip_source_error(output.get()), "npz", absl::StatusCode::kInternal);
  }
  std::string bytes(stat.size, '\0');
  uint64_t have = 0;
  while (have < bytes.size()) {
    const zip_int64_t n = zip_source_read(output.get(), bytes.data() + have, bytes.size() - have);
    if (n <= 0) break;
    have += static_cast<uint64_t>(n);
  }
  zip_source_close(output.get());
  if (have != bytes.size()) {
    return absl::InternalError(absl::StrCat("npz: read ", have, " of the archive's ",
                                            bytes.size(), " bytes back from libzip"));
  }
  return bytes;
}

absl::Status WriteNpz(const std::string& path, const NpzArrays& arrays, bool compress) {
  absl::StatusOr<std::string> bytes = FormatNpz(arrays, compress);
  if (!bytes.ok()) {
    return absl::Status(bytes.status().code(), absl::StrCat(path, ": ", bytes.status().message()));
  }
  return WriteFileAtomically(path, *bytes);
}

}  // namespace smd
