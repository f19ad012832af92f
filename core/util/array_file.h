// Named arrays in one checksummed smd file: the format of the model files (.smdmodel,
// .smdshape; core/model/model_bundle.h).
//
//   magic (8 bytes) | u32 version | u64 payload size | payload | u32 CRC-32 of all before
//   payload = u32 count, then per array in name order:
//             u32 name size | name (UTF-8) | u64 .npy size | .npy bytes (core/util/npz.h)
//
// Why not LibTorch's own archive: its reader parses and compiles TorchScript type
// declarations from the file, and a crafted file crashes it (a SEGV in LibTorch 1.13,
// found by fuzz/model_bundle_fuzzer.cc). This format holds only names, dtypes, shapes and
// bytes, read by bounds-checked code that the fuzzers reach whole, and any NumPy can read
// its arrays. Torch-free: core/model/module_arrays.h turns tensors and modules into arrays.
//
//   SMD_RETURN_IF_ERROR(WriteArrayFile("m.smdmodel", "SMDMODEL", 3, arrays));
//   SMD_ASSIGN_OR_RETURN(NpzArrays arrays, ReadArrayFile("m.smdmodel", "SMDMODEL", 3));
#ifndef SMD_CORE_UTIL_ARRAY_FILE_H_
#define SMD_CORE_UTIL_ARRAY_FILE_H_

#include <cstdint>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/util/npz.h"

namespace smd {

// The file's bytes. REQUIRES: magic.size() == 8; every array satisfies FormatNpy's
// precondition. INVALID_ARGUMENT for an empty name.
absl::StatusOr<std::string> FormatArrayFile(absl::string_view magic, uint32_t version,
                                            const NpzArrays& arrays);

// Parses FormatArrayFile's bytes; `source` names the file in errors. DATA_LOSS for a bad
// magic, size or checksum, a truncated entry, an empty or repeated name, or bytes after the
// last entry; the .npy parser's error (naming the entry) for a bad array; FAILED_PRECONDITION
// if the version is not `version` (the message gives both).
absl::StatusOr<NpzArrays> ParseArrayFile(absl::string_view bytes, absl::string_view source,
                                         absl::string_view magic, uint32_t version);

// FormatArrayFile written atomically (core/util/file_util.h).
absl::Status WriteArrayFile(const std::string& path, absl::string_view magic, uint32_t version,
                            const NpzArrays& arrays);
// ParseArrayFile of the file's contents; NOT_FOUND if it does not exist.
absl::StatusOr<NpzArrays> ReadArrayFile(const std::string& path, absl::string_view magic,
                                        uint32_t version);

// A string stored as a 1-D uint8 array (JSON metadata), and back. GetStringArray: NOT_FOUND
// naming `key` if absent, DATA_LOSS if it is not a 1-D uint8 array.
NpyArray MakeStringArray(absl::string_view text);
absl::StatusOr<std::string> GetStringArray(const NpzArrays& arrays, const std::string& key,
                                           absl::string_view source);

}  // namespace smd

#endif  // SMD_CORE_UTIL_ARRAY_FILE_H_
