#include "core/util/array_file.h"

#include "absl/strings/str_cat.h"
#include "core/util/byte_io.h"
#include "core/util/checksum.h"
#include "core/util/file_util.h"
#include "core/util/status_macros.h"

namespace smd {
namespace {

// magic + version + payload size; the CRC-32 follows the payload.
size_t HeaderSize(absl::string_view magic) { return magic.size() + 4 + 8; }

}  // namespace

absl::StatusOr<std::string> FormatArrayFile(absl::string_view magic, uint32_t version,
                                            const NpzArrays& arrays) {
  ByteWriter payload;
  payload.PutU32(static_cast<uint32_t>(arrays.size()));
  for (const auto& [name, array] : arrays) {
    if (name.empty()) return absl::InvalidArgumentError("an array has an empty name");
    const std::string npy = FormatNpy(array);
    payload.PutString(name);
    payload.PutU64(npy.size());
    payload.PutRaw(npy.data(), npy.size());
  }
  ByteWriter w;
  w.PutRaw(magic.data(), magic.size());
  w.PutU32(version);
  w.PutU64(payload.size());
  w.PutRaw(payload.bytes().data(), payload.size());
  w.PutU32(Crc32(w.bytes().data(), w.size()));
  return w.Release();
}

absl::StatusOr<NpzArrays> ParseArrayFile(absl::string_view bytes, absl::string_view source,
                                         absl::string_view magic, uint32_t version) {
  const std::string src(source);
  const size_t header = HeaderSize(magic);
  if (bytes.size() < header + 4 || bytes.substr(0, magic.size()) != magic) {
    return absl::DataLossError(absl::StrCat(src, ": not a ", magic, " file (bad magic)"));
  }
  ByteReader crc_reader(bytes.substr(bytes.size() - 4), src);
  SMD_ASSIGN_OR_RETURN(uint32_t stored_crc, crc_reader.GetU32("crc32"));
  if (Crc32(bytes.data(), bytes.size() - 4) != stored_crc) {
    return absl::DataLossError(absl::StrCat(src, ": checksum mismatch (file corrupted)"));
  }
  ByteReader r(bytes.substr(magic.size(), bytes.size() - magic.size() - 4), src);
  SMD_ASSIGN_OR_RETURN(uint32_t file_version, r.GetU32("version"));
  if (file_version != version) {
    return absl::FailedPreconditionError(absl::StrCat(
        src, ": format version ", file_version, ", this build reads version ", version));
  }
  SMD_ASSIGN_OR_RETURN(uint64_t size, r.GetU64("payload size"));
  if (size != r.remaining()) {
    return absl::DataLossError(absl::StrCat(src, ": payload size mismatch"));
  }
  SMD_ASSIGN_OR_RETURN(uint32_t count, r.GetU32("array count"));
  NpzArrays arrays;
  for (uint32_t i = 0; i < count; ++i) {
    const std::string field = absl::StrCat("array ", i);
    SMD_ASSIGN_OR_RETURN(std::string name, r.GetString(field + " name"));
    if (name.empty()) return absl::DataLossError(absl::StrCat(src, ": ", field, " has an empty name"));
    SMD_ASSIGN_OR_RETURN(uint64_t npy_size, r.GetU64(field + " size"));
    SMD_ASSIGN_OR_RETURN(absl::string_view npy, r.GetBytes(absl::StrCat("array \"", name, "\""), npy_size));
    SMD_ASSIGN_OR_RETURN(NpyArray array, ParseNpy(npy, absl::StrCat(src, ": array \"", name, "\"")));
    if (!arrays.emplace(std::move(name), std::move(array)).second) {
      return absl::DataLossError(absl::StrCat(src, ": ", field, "'s name appears twice"));
    }
  }
  if (r.remaining() != 0) {
    return absl::DataLossError(absl::StrCat(src, ": ", r.remaining(), " bytes after the last array"));
  }
  return arrays;
}

absl::Status WriteArrayFile(const std::string& path, absl::string_view magic, uint32_t version,
                            const NpzArrays& arrays) {
  SMD_ASSIGN_OR_RETURN(std::string bytes, FormatArrayFile(magic, version, arrays));
  return WriteFileAtomically(path, bytes);
}

absl::StatusOr<NpzArrays> ReadArrayFile(const std::string& path, absl::string_view magic,
                                        uint32_t version) {
  SMD_ASSIGN_OR_RETURN(std::string bytes, ReadFileToString(path));
  return ParseArrayFile(bytes, path, magic, version);
}

NpyArray MakeStringArray(absl::string_view text) {
  return MakeNpyArray({static_cast<int64_t>(text.size())}, reinterpret_cast<const uint8_t*>(text.data()));
}

absl::StatusOr<std::string> GetStringArray(const NpzArrays& arrays, const std::string& key,
                                           absl::string_view source) {
  auto it = arrays.find(key);
  if (it == arrays.end()) {
    return absl::NotFoundError(absl::StrCat(source, ": entry \"", key, "\" is missing"));
  }
  if (it->second.dtype != NpyDtype::kUInt8 || it->second.ndim() != 1) {
    return absl::DataLossError(absl::StrCat(source, ": entry \"", key, "\" is not a string (1-D uint8)"));
  }
  return it->second.data;
}

}  // namespace smd
