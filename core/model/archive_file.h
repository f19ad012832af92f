// LibTorch archives as smd files, for training checkpoints (module weights and the
// optimiser's state, which LibTorch serialises only this way):
//
//   magic (8 bytes) | u32 version | u64 payload size | payload | u32 CRC-32 of all before
//
// The payload is a torch::serialize archive. The wrapper adds what smd asks of every
// binary file: a magic that names the kind of file, a format version, a checksum, and an
// atomic write (core/util/file_util.h), so a crash never leaves half a checkpoint.
//
// Only for files a run writes for itself: LibTorch's reader compiles TorchScript type
// declarations from the archive and a crafted one crashes it (fuzz/README.md). Model files,
// which are passed around, are array files (core/util/array_file.h) instead.
#ifndef SMD_CORE_MODEL_ARCHIVE_FILE_H_
#define SMD_CORE_MODEL_ARCHIVE_FILE_H_

#include <cstdint>
#include <memory>
#include <string>

#include <torch/serialize/input-archive.h>
#include <torch/serialize/output-archive.h>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"
#include "core/util/torch_status.h"

namespace smd {

// REQUIRES: magic.size() == 8.
absl::Status WriteArchiveFile(const std::string& path, absl::string_view magic, uint32_t version,
                              torch::serialize::OutputArchive& archive);

// NOT_FOUND if missing; DATA_LOSS naming `path` on a bad magic, size or checksum;
// FAILED_PRECONDITION if the version is not `version`. Tensors are loaded onto `device`.
absl::StatusOr<std::unique_ptr<torch::serialize::InputArchive>> ReadArchiveFile(
    const std::string& path, absl::string_view magic, uint32_t version,
    const c10::Device& device = c10::Device(c10::kCPU));

// Strings stored in archives (JSON metadata).
void WriteString(torch::serialize::OutputArchive& archive, const std::string& key,
                 const std::string& value);
// NOT_FOUND naming `key` if absent or not a string.
absl::StatusOr<std::string> ReadString(torch::serialize::InputArchive& archive,
                                       const std::string& key);
// A tensor entry; NOT_FOUND naming `key` if absent.
absl::StatusOr<at::Tensor> ReadTensor(torch::serialize::InputArchive& archive,
                                      const std::string& key);


// A module's weights as a nested archive under `key`. M is a TORCH_MODULE holder.
template <typename M>
void WriteModule(torch::serialize::OutputArchive& archive, const std::string& key, M& module) {
  torch::serialize::OutputArchive sub;
  module->save(sub);
  archive.write(key, sub);
}

// DATA_LOSS naming `source` and `key` if the entry is missing; the load's own error
// (usually weights that do not fit the module's config) otherwise.
template <typename M>
absl::Status ReadModule(torch::serialize::InputArchive& archive, const std::string& key,
                        M& module, const std::string& source) {
  torch::serialize::InputArchive sub;
  if (!archive.try_read(key, sub)) {
    return absl::DataLossError(absl::StrCat(source, ": the \"", key, "\" weights are missing"));
  }
  return TorchCall(absl::StrCat(source, ": loading the \"", key,
                                "\" weights (do they match the stored config?)"),
                   [&] { module->load(sub); });
}

}  // namespace smd

#endif  // SMD_CORE_MODEL_ARCHIVE_FILE_H_
