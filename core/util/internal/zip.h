// A minimal ZIP container, enough for NumPy's .npz files: reading entries that are stored
// or deflated (CRC-32 checked), and writing stored or deflated entries. Private to
// core/util/npz.cc; everything else uses npz.h.
//
//   SMD_ASSIGN_OR_RETURN(std::vector<ZipEntry> entries, ParseZip(bytes, "model.npz"));
//   SMD_ASSIGN_OR_RETURN(std::string archive, FormatZip(entries, /*deflate=*/true));
//
// Reading trusts the central directory (not the local headers, which NumPy writes with
// placeholder zip64 sizes), understands the zip64 extended-information extra field of a
// central-directory record, and refuses encrypted entries, other compression methods,
// multi-disk archives and zip64 end-of-central-directory records (more than 65,535 entries
// or archives over 4 GiB) with a clear error.
#ifndef SMD_CORE_UTIL_INTERNAL_ZIP_H_
#define SMD_CORE_UTIL_INTERNAL_ZIP_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace smd::internal {

struct ZipEntry {
  std::string name;  // as stored, e.g. "v_template.npy"
  std::string data;  // uncompressed bytes
};

// Parses a whole archive held in memory. Entries come in central-directory order;
// directory entries (names ending in '/') are skipped. DATA_LOSS naming `source` and the
// entry for truncation, a bad signature, inflate errors, a size or CRC-32 mismatch;
// UNIMPLEMENTED for encryption, unknown methods and zip64 archives.
absl::StatusOr<std::vector<ZipEntry>> ParseZip(absl::string_view bytes,
                                               absl::string_view source);

// Formats an archive of `entries` in order, deflated (zlib level 6) or stored, with a
// fixed timestamp (1980-01-01 00:00) so equal inputs give equal bytes. INVALID_ARGUMENT
// for an empty or duplicate name, or for sizes needing zip64 (over 4 GiB, or more than
// 65,535 entries).
absl::StatusOr<std::string> FormatZip(const std::vector<ZipEntry>& entries, bool deflate);

}  // namespace smd::internal

#endif  // SMD_CORE_UTIL_INTERNAL_ZIP_H_
