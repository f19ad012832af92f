// NumPy's .npy arrays and .npz archives: the exchange format of SMPL-family model files,
// AMASS motion and smd's NPZ export.
//
//   SMD_ASSIGN_OR_RETURN(NpzArrays arrays, ReadNpz("SMPL_NEUTRAL.npz"));
//   const NpyArray& v = arrays.at("v_template");          // shape {6890, 3}
//   std::vector<float> xyz = v.ToFloat();                  // C order, converted
//
//   NpzArrays out;
//   out["trans"] = MakeNpyArray({frames, 3}, translations);   // std::vector<float>
//   SMD_RETURN_IF_ERROR(WriteNpz("motion.npz", out, /*compress=*/true));
//
// Supported dtypes: float32 ('<f4'), float64 ('<f8'), int32 ('<i4'), int64 ('<i8'),
// uint32 ('<u4'), uint8 ('|u1') and bool ('|b1'). Big-endian files ('>f4', ...) are
// byte-swapped on load; Fortran-order arrays are transposed to C order on load, so an
// NpyArray in memory is always little-endian and C order. Unicode strings ('<U<n>', e.g.
// AMASS's `gender`) are kept as UCS-4 and read with ToStrings(); objects ('|O', i.e.
// pickles such as SMPL's original .pkl contents) and structured dtypes are refused.
#ifndef SMD_CORE_UTIL_NPZ_H_
#define SMD_CORE_UTIL_NPZ_H_

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace smd {

// kUnicode: fixed-length UCS-4 strings, NpyArray::string_length characters each.
enum class NpyDtype { kFloat32, kFloat64, kInt32, kInt64, kUInt32, kUInt8, kBool, kUnicode };

// Bytes per element (4, 8, 4, 8, 4, 1, 1; per character, 4, for kUnicode).
size_t NpyItemSize(NpyDtype dtype);
// NumPy's little-endian descriptor, e.g. "<f4", "|b1" ("<U" for kUnicode, without length).
absl::string_view NpyDescr(NpyDtype dtype);

// One array. `data` holds num_elements() * NpyItemSize(dtype) bytes, little-endian, in C
// (row-major) order. A value type: copyable and movable.
struct NpyArray {
  NpyDtype dtype = NpyDtype::kFloat64;
  std::vector<int64_t> shape;  // {} is a scalar (one element)
  std::string data;
  int string_length = 0;  // characters per element, kUnicode only

  // Bytes per element: NpyItemSize(dtype), times string_length for kUnicode.
  size_t item_size() const;

  // The product of `shape` (1 for a scalar).
  int64_t num_elements() const;
  int ndim() const { return static_cast<int>(shape.size()); }

  // Every element converted with static_cast (bool as 0/1; to ToInt64, floating values
  // beyond int64's range saturate and NaN is 0), in C order. Integers beyond
  // 2^24 lose precision as float, as they would in NumPy.
  std::vector<float> ToFloat() const;
  std::vector<double> ToDouble() const;
  std::vector<int64_t> ToInt64() const;
  // kUnicode elements as UTF-8 (trailing NULs, NumPy's padding, dropped); for any other
  // dtype, an empty vector.
  std::vector<std::string> ToStrings() const;
};

// A kUnicode array of `shape` holding `values` (C order), padded to the longest.
// REQUIRES: values.size() == product(shape); values are ASCII or UTF-8.
NpyArray MakeNpyStringArray(std::vector<int64_t> shape, const std::vector<std::string>& values);

using NpzArrays = std::map<std::string, NpyArray>;  // entry name without ".npy" -> array

template <typename T>
struct NpyDtypeOf;
template <> struct NpyDtypeOf<float> { static constexpr NpyDtype value = NpyDtype::kFloat32; };
template <> struct NpyDtypeOf<double> { static constexpr NpyDtype value = NpyDtype::kFloat64; };
template <> struct NpyDtypeOf<int32_t> { static constexpr NpyDtype value = NpyDtype::kInt32; };
template <> struct NpyDtypeOf<int64_t> { static constexpr NpyDtype value = NpyDtype::kInt64; };
template <> struct NpyDtypeOf<uint32_t> { static constexpr NpyDtype value = NpyDtype::kUInt32; };
template <> struct NpyDtypeOf<uint8_t> { static constexpr NpyDtype value = NpyDtype::kUInt8; };

// An array of `shape` holding `values` (C order); the dtype follows T.
// REQUIRES: `values` points at product(shape) elements; every dimension >= 0.
template <typename T>
NpyArray MakeNpyArray(std::vector<int64_t> shape, const T* values) {
  NpyArray a;
  a.dtype = NpyDtypeOf<T>::value;
  a.shape = std::move(shape);
  a.data.assign(reinterpret_cast<const char*>(values), a.num_elements() * sizeof(T));
  return a;
}
// REQUIRES: values.size() == product(shape).
template <typename T>
NpyArray MakeNpyArray(std::vector<int64_t> shape, const std::vector<T>& values) {
  return MakeNpyArray(std::move(shape), values.data());
}

// Parses one .npy file (format versions 1.0, 2.0 and 3.0). `source` names it in errors,
// e.g. "model.npz: entry 'shapedirs.npy'". INVALID_ARGUMENT for a bad magic string, a
// malformed header or an unsupported dtype (the message quotes the descriptor); DATA_LOSS
// when the data is shorter or longer than the shape says.
absl::StatusOr<NpyArray> ParseNpy(absl::string_view bytes, absl::string_view source);

// The .npy bytes of `array` (version 1.0, or 2.0 for headers over 64 KiB), header padded
// so the data starts 64-byte aligned, as NumPy writes it.
// REQUIRES: array.data.size() == array.num_elements() * array.item_size().
std::string FormatNpy(const NpyArray& array);

// Parses .npz bytes: every zip entry (stored or deflated, CRC-32 checked) is parsed as
// .npy and keyed by its name without a ".npy" suffix. The ZIP container is read by libzip,
// zip64 records and data descriptors (NumPy writes both) included, with every local header
// checked against the central directory. Errors name `source` and the entry: DATA_LOSS for
// a bad zip signature, truncation, inconsistent headers, corrupt deflate data, a size or
// CRC-32 mismatch, or an entry name appearing twice; UNIMPLEMENTED for encrypted entries,
// compression methods other than stored and deflated, and multi-disk archives.
absl::StatusOr<NpzArrays> ParseNpz(absl::string_view bytes, absl::string_view source);

// Reads and parses `path` as ParseNpz does, reading entries from the file one at a time
// (the file is not held in memory whole); NOT_FOUND if it does not exist.
absl::StatusOr<NpzArrays> ReadNpz(const std::string& path);

// The .npz bytes of `arrays` (entries "<name>.npy" in name order), deflated at zlib level
// 6 if `compress` (like numpy.savez_compressed) or stored (numpy.savez), written by libzip
// with a fixed timestamp (1980-01-01 00:00) so that equal arrays give equal bytes; zip64
// records where sizes need them (over 4 GiB, more than 65,535 entries). INVALID_ARGUMENT
// for an empty name, a name with a NUL byte or over 65,531 bytes; INTERNAL if libzip fails.
// REQUIRES: every array satisfies FormatNpy's precondition.
absl::StatusOr<std::string> FormatNpz(const NpzArrays& arrays, bool compress);

// Writes FormatNpz(arrays, compress) to `path` atomically.
absl::Status WriteNpz(const std::string& path, const NpzArrays& arrays, bool compress);

}  // namespace smd

#endif  // SMD_CORE_UTIL_NPZ_H_
