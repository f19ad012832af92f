#include "core/model/archive_file.h"

#include <sstream>

#include <torch/torch.h>

#include "absl/strings/str_cat.h"
#include "core/util/byte_io.h"
#include "core/util/checksum.h"
#include "core/util/file_util.h"
#include "core/util/status_macros.h"
#include "core/util/torch_status.h"

namespace smd {

absl::Status WriteArchiveFile(const std::string& path, absl::string_view magic, uint32_t version,
                              torch::serialize::OutputArchive& archive) {
  std::ostringstream payload;
  SMD_RETURN_IF_ERROR(TorchCall(absl::StrCat("serialising ", path),
                                [&] { archive.save_to(payload); }));
  const std::string bytes = payload.str();
  ByteWriter w;
  w.PutRaw(magic.data(), magic.size());
  w.PutU32(version);
  w.PutU64(bytes.size());
  w.PutRaw(bytes.data(), bytes.size());
  const uint32_t crc = Crc32(w.bytes().data(), w.size());
  w.PutU32(crc);
  return WriteFileAtomically(path, w.bytes());
}

absl::StatusOr<std::unique_ptr<torch::serialize::InputArchive>> ReadArchiveFile(
    const std::string& path, absl::string_view magic, uint32_t version, const c10::Device& device) {
  SMD_ASSIGN_OR_RETURN(std::string bytes, ReadFileToString(path));
  const size_t header = magic.size() + 12;
  if (bytes.size() < header + 4 || absl::string_view(bytes).substr(0, magic.size()) != magic) {
    return absl::DataLossError(absl::StrCat(path, ": not a ", magic, " file (bad magic)"));
  }
  ByteReader crc_reader(absl::string_view(bytes).substr(bytes.size() - 4), path);
  SMD_ASSIGN_OR_RETURN(uint32_t stored_crc, crc_reader.GetU32("crc32"));
  if (Crc32(bytes.data(), bytes.size() - 4) != stored_crc) {
    return absl::DataLossError(absl::StrCat(path, ": checksum mismatch (file corrupted)"));
  }
  ByteReader r(absl::string_view(bytes).substr(magic.size()), path);
  SMD_ASSIGN_OR_RETURN(uint32_t file_version, r.GetU32("version"));
  SMD_ASSIGN_OR_RETURN(uint64_t size, r.GetU64("payload size"));
  if (file_version != version) {
    return absl::FailedPreconditionError(absl::StrCat(
        path, ": format version ", file_version, ", this build reads version ", version));
  }
  if (size != bytes.size() - header - 4) {
    return absl::DataLossError(absl::StrCat(path, ": payload size mismatch"));
  }
  auto archive = std::make_unique<torch::serialize::InputArchive>();
  SMD_RETURN_IF_ERROR(TorchCall(absl::StrCat("reading ", path), [&] {
    archive->load_from(bytes.data() + header, size, device);
  }));
  return archive;
}

void WriteString(torch::serialize::OutputArchive& archive, const std::string& key,
                 const std::string& value) {
  archive.write(key, c10::IValue(value));
}

absl::StatusOr<std::string> ReadString(torch::serialize::InputArchive& archive,
                                       const std::string& key) {
  c10::IValue value;
  if (!archive.try_read(key, value) || !value.isString()) {
    return absl::NotFoundError(absl::StrCat("archive entry \"", key, "\" is missing"));
  }
  return value.toStringRef();
}

absl::StatusOr<at::Tensor> ReadTensor(torch::serialize::InputArchive& archive,
                                      const std::string& key) {
  torch::Tensor tensor;
  if (!archive.try_read(key, tensor)) {
    return absl::NotFoundError(absl::StrCat("archive entry \"", key, "\" is missing"));
  }
  return tensor;
}

}  // namespace smd
