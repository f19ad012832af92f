#include "core/util/byte_io.h"

#include "absl/strings/str_cat.h"

namespace smd {

void ByteWriter::PutString(absl::string_view s) {
  PutU32(static_cast<uint32_t>(s.size()));
  PutRaw(s.data(), s.size());
}

absl::StatusOr<std::string> ByteReader::GetString(absl::string_view field) {
  absl::StatusOr<uint32_t> size = GetU32(field);
  if (!size.ok()) return size.status();
  absl::Status s = Need(field, *size);
  if (!s.ok()) return s;
  std::string out(bytes_.substr(pos_, *size));
  pos_ += *size;
  return out;
}

absl::StatusOr<absl::string_view> ByteReader::GetBytes(absl::string_view field, size_t size) {
  absl::Status s = Need(field, size);
  if (!s.ok()) return s;
  const absl::string_view out = bytes_.substr(pos_, size);
  pos_ += size;
  return out;
}

absl::Status ByteReader::Need(absl::string_view field, size_t size) const {
  if (size > bytes_.size() - pos_) {
    return absl::DataLossError(absl::StrCat(source_, ": truncated while reading ", field,
                                            " at byte ", pos_, " (need ", size, " bytes, ",
                                            bytes_.size() - pos_, " left)"));
  }
  return absl::OkStatus();
}

}  // namespace smd
