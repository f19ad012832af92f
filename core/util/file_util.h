// Whole-file reads and atomic writes.
//
// Every file smd writes goes through WriteFileAtomically: the bytes land in a temporary
// file beside the target, are flushed to disk, and replace the target with rename(2), so a
// crash or a full disk never leaves a half-written model, basis or dataset behind.
//
//   SMD_ASSIGN_OR_RETURN(std::string bytes, ReadFileToString("mesh.ply"));
//   SMD_RETURN_IF_ERROR(WriteFileAtomically("out.ply", bytes));
#ifndef SMD_CORE_UTIL_FILE_UTIL_H_
#define SMD_CORE_UTIL_FILE_UTIL_H_

#include <string>
#include "absl/strings/string_view.h"

#include "absl/status/status.h"
#include "absl/status/statusor.h"

namespace smd {

// Reads the whole file. NOT_FOUND if it does not exist; the message names the path.
absl::StatusOr<std::string> ReadFileToString(const std::string& path);

// Writes `data` to `path` atomically (temporary file, fsync, rename). Creates missing
// parent directories. On failure the previous content of `path`, if any, is untouched.
absl::Status WriteFileAtomically(const std::string& path, absl::string_view data);

}  // namespace smd

#endif  // SMD_CORE_UTIL_FILE_UTIL_H_
