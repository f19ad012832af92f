// Little-endian binary encoding for smd's file formats (basis, body model, dataset shards).
//
//   ByteWriter w;
//   w.PutU32(kMagic); w.PutF64Array(values.data(), values.size());
//   ByteReader r(bytes, "model.smdbasis");
//   SMD_ASSIGN_OR_RETURN(uint32_t magic, r.GetU32("magic"));
//
// Readers are bounds-checked: a truncated file gives DATA_LOSS naming the file and the
// field being read, never a read past the end.
#ifndef SMD_CORE_UTIL_BYTE_IO_H_
#define SMD_CORE_UTIL_BYTE_IO_H_

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include "absl/strings/string_view.h"

#include "absl/status/status.h"
#include "absl/status/statusor.h"

namespace smd {

// smd's binary formats are little-endian; every supported target (x86-64, aarch64) is too,
// so values are copied as they are in memory.
static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "smd assumes a little-endian host");

// Appends encoded values to a growing string. Thread-compatible.
class ByteWriter {
 public:
  void PutU32(uint32_t v) { PutRaw(&v, sizeof v); }
  void PutU64(uint64_t v) { PutRaw(&v, sizeof v); }
  void PutI32(int32_t v) { PutRaw(&v, sizeof v); }
  void PutF32(float v) { PutRaw(&v, sizeof v); }
  void PutF64(double v) { PutRaw(&v, sizeof v); }
  // Length-prefixed (u32) UTF-8 string.
  void PutString(absl::string_view s);
  void PutRaw(const void* data, size_t size) {
    bytes_.append(static_cast<const char*>(data), size);
  }
  template <typename T>
  void PutArray(const T* data, size_t count) { PutRaw(data, count * sizeof(T)); }

  size_t size() const { return bytes_.size(); }
  const std::string& bytes() const { return bytes_; }
  std::string Release() { return std::move(bytes_); }

 private:
  std::string bytes_;
};

// Reads encoded values from a byte range it does not own; the range must outlive it.
class ByteReader {
 public:
  // `source` names the file in error messages.
  ByteReader(absl::string_view bytes, std::string source)
      : bytes_(bytes), source_(std::move(source)) {}

  absl::StatusOr<uint32_t> GetU32(absl::string_view field) { return Get<uint32_t>(field); }
  absl::StatusOr<uint64_t> GetU64(absl::string_view field) { return Get<uint64_t>(field); }
  absl::StatusOr<int32_t> GetI32(absl::string_view field) { return Get<int32_t>(field); }
  absl::StatusOr<float> GetF32(absl::string_view field) { return Get<float>(field); }
  absl::StatusOr<double> GetF64(absl::string_view field) { return Get<double>(field); }
  absl::StatusOr<std::string> GetString(absl::string_view field);
  // The next `size` bytes, not copied: a view into the reader's range.
  absl::StatusOr<absl::string_view> GetBytes(absl::string_view field, size_t size);
  // Copies `count` values into `out`.
  template <typename T>
  absl::Status GetArray(absl::string_view field, T* out, size_t count) {
    absl::Status s = Need(field, count * sizeof(T));
    if (!s.ok()) return s;
    // memcpy's pointers must be valid even for 0 bytes; an empty vector's data() is null.
    if (count > 0) std::memcpy(out, bytes_.data() + pos_, count * sizeof(T));
    pos_ += count * sizeof(T);
    return absl::OkStatus();
  }

  size_t position() const { return pos_; }
  size_t remaining() const { return bytes_.size() - pos_; }
  const std::string& source() const { return source_; }

 private:
  template <typename T>
  absl::StatusOr<T> Get(absl::string_view field) {
    T v;
    absl::Status s = GetArray(field, &v, 1);
    if (!s.ok()) return s;
    return v;
  }
  absl::Status Need(absl::string_view field, size_t size) const;

  absl::string_view bytes_;
  std::string source_;
  size_t pos_ = 0;
};

}  // namespace smd

#endif  // SMD_CORE_UTIL_BYTE_IO_H_
