#include "core/util/internal/zip.h"

#include <zlib.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <set>

#include "absl/strings/str_cat.h"
#include "core/util/byte_io.h"
#include "core/util/checksum.h"

namespace smd::internal {
namespace {

// Record signatures and sizes from PKWARE's APPNOTE.TXT (section 4.3).
constexpr uint32_t kLocalHeaderSignature = 0x04034b50;
constexpr uint32_t kCentralHeaderSignature = 0x02014b50;
constexpr uint32_t kEndOfCentralDirSignature = 0x06054b50;
constexpr uint32_t kZip64EndLocatorSignature = 0x07064b50;
constexpr size_t kLocalHeaderSize = 30;
constexpr size_t kCentralHeaderSize = 46;
constexpr size_t kEndOfCentralDirSize = 22;
constexpr size_t kMaxCommentSize = 0xffff;
constexpr uint16_t kZip64ExtraTag = 0x0001;
constexpr uint16_t kMethodStored = 0;
constexpr uint16_t kMethodDeflated = 8;
constexpr uint16_t kFlagEncrypted = 0x0001;
constexpr uint32_t kZip64Marker = 0xffffffff;
// 1980-01-01 00:00 in MS-DOS date/time: the earliest representable, used by every write.
constexpr uint16_t kDosTime = 0;
constexpr uint16_t kDosDate = (0 << 9) | (1 << 5) | 1;

uint16_t Le16(const char* p) {
  uint16_t v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
uint32_t Le32(const char* p) {
  uint32_t v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
uint64_t Le64(const char* p) {
  uint64_t v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

struct CentralRecord {
  std::string name;
  uint16_t flags = 0;
  uint16_t method = 0;
  uint32_t crc = 0;
  uint64_t compressed_size = 0;
  uint64_t uncompressed_size = 0;
  uint64_t local_offset = 0;
};

// Replaces 0xffffffff placeholders in `record` with the values of a zip64 extra field
// (APPNOTE 4.5.3: present fields in the order uncompressed, compressed, offset).
absl::Status ApplyZip64Extra(absl::string_view extra, bool need_uncompressed,
                             bool need_compressed, bool need_offset, CentralRecord* record,
                             absl::string_view where) {
  size_t pos = 0;
  while (pos + 4 <= extra.size()) {
    const uint16_t tag = Le16(extra.data() + pos);
    const uint16_t size = Le16(extra.data() + pos + 2);
    pos += 4;
    if (pos + size > extra.size()) break;
    if (tag == kZip64ExtraTag) {
      size_t field = pos;
      const size_t end = pos + size;
      auto take = [&](uint64_t* out) -> bool {
        if (field + 8 > end) return false;
        *out = Le64(extra.data() + field);
        field += 8;
        return true;
      };
      if ((need_uncompressed && !take(&record->uncompressed_size)) ||
          (need_compressed && !take(&record->compressed_size)) ||
          (need_offset && !take(&record->local_offset))) {
        return absl::DataLossError(absl::StrCat(where, ": zip64 extra field too short"));
      }
      return absl::OkStatus();
    }
    pos += size;
  }
  return absl::DataLossError(
      absl::StrCat(where, ": sizes are zip64 placeholders but there is no zip64 extra field"));
}

absl::Status Inflate(absl::string_view compressed, std::string* out, absl::string_view where) {
  z_stream stream;
  std::memset(&stream, 0, sizeof stream);
  // Negative window bits: raw deflate data, as ZIP stores it (no zlib header or adler).
  if (inflateInit2(&stream, -MAX_WBITS) != Z_OK) {
    return absl::InternalError(absl::StrCat(where, ": inflateInit2 failed"));
  }
  stream.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(compressed.data()));
  stream.next_out = reinterpret_cast<Bytef*>(out->data());
  size_t in_left = compressed.size();
  size_t out_left = out->size();
  int rc = Z_OK;
  // zlib counts in uInt (32 bits): feed both buffers in chunks.
  constexpr size_t kChunk = 1u << 30;
  while (true) {
    if (stream.avail_in == 0 && in_left > 0) {
      stream.avail_in = static_cast<uInt>(std::min(in_left, kChunk));
      in_left -= stream.avail_in;
    }
    if (stream.avail_out == 0 && out_left > 0) {
      stream.avail_out = static_cast<uInt>(std::min(out_left, kChunk));
      out_left -= stream.avail_out;
    }
    const uInt avail_in_before = stream.avail_in;
    const uInt avail_out_before = stream.avail_out;
    rc = inflate(&stream, Z_NO_FLUSH);
    if (rc == Z_STREAM_END) break;
    if (rc == Z_BUF_ERROR && stream.avail_out == 0 && out_left == 0) {
      rc = Z_BUF_ERROR;  // more output than the central directory promised
      break;
    }
    if (rc != Z_OK && rc != Z_BUF_ERROR) break;
    if (stream.avail_in == avail_in_before && stream.avail_out == avail_out_before &&
        in_left == 0) {
      break;  // no progress and no more input: truncated stream
    }
  }
  const uint64_t produced = stream.total_out;
  const std::string message = stream.msg != nullptr ? stream.msg : "";
  inflateEnd(&stream);
  if (rc != Z_STREAM_END) {
    return absl::DataLossError(absl::StrCat(
        where, ": deflate data is corrupt or truncated",
        message.empty() ? "" : absl::StrCat(" (zlib: ", message, ")")));
  }
  if (produced != out->size()) {
    return absl::DataLossError(absl::StrCat(where, ": inflated to ", produced,
                                            " bytes, the central directory says ",
                                            out->size()));
  }
  return absl::OkStatus();
}

absl::StatusOr<std::string> Deflate(absl::string_view data, absl::string_view name) {
  z_stream stream;
  std::memset(&stream, 0, sizeof stream);
  if (deflateInit2(&stream, /*level=*/6, Z_DEFLATED, -MAX_WBITS, /*memLevel=*/8,
                   Z_DEFAULT_STRATEGY) != Z_OK) {
    return absl::InternalError(absl::StrCat(name, ": deflateInit2 failed"));
  }
  std::string out(deflateBound(&stream, data.size()), '\0');
  stream.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
  stream.avail_in = static_cast<uInt>(data.size());  // < 4 GiB: checked by the caller
  stream.next_out = reinterpret_cast<Bytef*>(out.data());
  stream.avail_out = static_cast<uInt>(out.size());
  const int rc = deflate(&stream, Z_FINISH);
  const uint64_t produced = stream.total_out;
  deflateEnd(&stream);
  if (rc != Z_STREAM_END) {
    return absl::InternalError(absl::StrCat(name, ": deflate failed (", rc, ")"));
  }
  out.resize(produced);
  return out;
}

}  // namespace

absl::StatusOr<std::vector<ZipEntry>> ParseZip(absl::string_view bytes,
                                               absl::string_view source) {
  if (bytes.size() < kEndOfCentralDirSize) {
    return absl::DataLossError(absl::StrCat(source, ": ", bytes.size(),
                                            " bytes is too short for a zip archive"));
  }
  // The end-of-central-directory record is the last 22 bytes plus a comment of up to
  // 64 KiB: scan backwards for its signature.
  size_t eocd = std::string::npos;
  const size_t lowest = bytes.size() > kEndOfCentralDirSize + kMaxCommentSize
                            ? bytes.size() - kEndOfCentralDirSize - kMaxCommentSize
                            : 0;
  for (size_t pos = bytes.size() - kEndOfCentralDirSize + 1; pos-- > lowest;) {
    if (Le32(bytes.data() + pos) == kEndOfCentralDirSignature &&
        pos + kEndOfCentralDirSize + Le16(bytes.data() + pos + 20) <= bytes.size()) {
      eocd = pos;
      break;
    }
  }
  if (eocd == std::string::npos) {
    return absl::DataLossError(absl::StrCat(
        source, ": not a zip archive (no end-of-central-directory record; bad magic or "
                "truncated file)"));
  }
  const char* e = bytes.data() + eocd;
  const uint16_t disk = Le16(e + 4);
  const uint16_t cd_disk = Le16(e + 6);
  const uint16_t count = Le16(e + 10);
  const uint32_t cd_size = Le32(e + 12);
  const uint32_t cd_offset = Le32(e + 16);
  if (eocd >= 20 && Le32(bytes.data() + eocd - 20) == kZip64EndLocatorSignature) {
    return absl::UnimplementedError(
        absl::StrCat(source, ": zip64 archives (over 4 GiB or 65,535 entries) are not supported"));
  }
  if (disk != 0 || cd_disk != 0 || Le16(e + 8) != count) {
    return absl::UnimplementedError(
        absl::StrCat(source, ": multi-disk zip archives are not supported"));
  }
  if (static_cast<uint64_t>(cd_offset) + cd_size > eocd) {
    return absl::DataLossError(absl::StrCat(
        source, ": central directory (offset ", cd_offset, ", ", cd_size,
        " bytes) lies outside the file; truncated?"));
  }

  std::vector<CentralRecord> records;
  std::set<std::string> names;
  size_t pos = cd_offset;
  for (int i = 0; i < count; ++i) {
    const std::string where = absl::StrCat(source, ": central directory entry ", i);
    if (pos + kCentralHeaderSize > eocd || Le32(bytes.data() + pos) != kCentralHeaderSignature) {
      return absl::DataLossError(absl::StrCat(where, ": bad signature or truncated"));
    }
    const char* c = bytes.data() + pos;
    CentralRecord r;
    r.flags = Le16(c + 8);
    r.method = Le16(c + 10);
    r.crc = Le32(c + 16);
    r.compressed_size = Le32(c + 20);
    r.uncompressed_size = Le32(c + 24);
    const uint16_t name_size = Le16(c + 28);
    const uint16_t extra_size = Le16(c + 30);
    const uint16_t comment_size = Le16(c + 32);
    r.local_offset = Le32(c + 42);
    if (pos + kCentralHeaderSize + name_size + extra_size + comment_size > eocd) {
      return absl::DataLossError(absl::StrCat(where, ": truncated"));
    }
    r.name.assign(c + kCentralHeaderSize, name_size);
    const absl::string_view extra(c + kCentralHeaderSize + name_size, extra_size);
    const std::string entry_where = absl::StrCat(source, ": entry '", r.name, "'");
    const bool big_u = r.uncompressed_size == kZip64Marker;
    const bool big_c = r.compressed_size == kZip64Marker;
    const bool big_o = r.local_offset == kZip64Marker;
    if (big_u || big_c || big_o) {
      absl::Status s = ApplyZip64Extra(extra, big_u, big_c, big_o, &r, entry_where);
      if (!s.ok()) return s;
    }
    pos += kCentralHeaderSize + name_size + extra_size + comment_size;
    if (!r.name.empty() && r.name.back() == '/') continue;  // a directory
    if (!names.insert(r.name).second) {
      return absl::DataLossError(absl::StrCat(entry_where, ": appears twice"));
    }
    records.push_back(std::move(r));
  }

  std::vector<ZipEntry> entries;
  entries.reserve(records.size());
  for (const CentralRecord& r : records) {
    const std::string where = absl::StrCat(source, ": entry '", r.name, "'");
    if (r.flags & kFlagEncrypted) {
      return absl::UnimplementedError(absl::StrCat(where, ": encrypted entries are not supported"));
    }
    if (r.method != kMethodStored && r.method != kMethodDeflated) {
      return absl::UnimplementedError(absl::StrCat(
          where, ": compression method ", r.method, " is not supported (only stored and deflated)"));
    }
    if (r.local_offset + kLocalHeaderSize > cd_offset ||
        Le32(bytes.data() + r.local_offset) != kLocalHeaderSignature) {
      return absl::DataLossError(absl::StrCat(where, ": bad local header signature at offset ",
                                              r.local_offset));
    }
    const char* l = bytes.data() + r.local_offset;
    // Only the local name and extra lengths are used: the sizes there may be zip64
    // placeholders or zeros (data descriptor), the central directory's are authoritative.
    const uint64_t data_offset = r.local_offset + kLocalHeaderSize + Le16(l + 26) + Le16(l + 28);
    if (data_offset > cd_offset || r.compressed_size > cd_offset - data_offset) {
      return absl::DataLossError(absl::StrCat(where, ": data (", r.compressed_size,
                                              " bytes) runs past the end; truncated file"));
    }
    const absl::string_view stored(bytes.data() + data_offset, r.compressed_size);
    ZipEntry entry;
    entry.name = r.name;
    if (r.method == kMethodStored) {
      if (r.compressed_size != r.uncompressed_size) {
        return absl::DataLossError(absl::StrCat(where, ": stored entry has compressed size ",
                                                r.compressed_size, " but size ",
                                                r.uncompressed_size));
      }
      entry.data.assign(stored.data(), stored.size());
    } else {
      entry.data.assign(r.uncompressed_size, '\0');
      absl::Status s = Inflate(stored, &entry.data, where);
      if (!s.ok()) return s;
    }
    const uint32_t crc = Crc32(entry.data.data(), entry.data.size());
    if (crc != r.crc) {
      return absl::DataLossError(absl::StrCat(where, ": CRC-32 mismatch (stored ",
                                              absl::Hex(r.crc), ", computed ", absl::Hex(crc),
                                              "); the file is corrupt"));
    }
    entries.push_back(std::move(entry));
  }
  return entries;
}

absl::StatusOr<std::string> FormatZip(const std::vector<ZipEntry>& entries, bool deflate) {
  constexpr uint64_t kLimit = 0xffffffffull;  // beyond this, zip64 would be needed
  if (entries.size() > 0xffff) {
    return absl::InvalidArgumentError(
        absl::StrCat("zip: ", entries.size(), " entries need zip64 (limit 65,535)"));
  }
  ByteWriter out;
  ByteWriter central;
  std::set<std::string> names;
  for (const ZipEntry& entry : entries) {
    if (entry.name.empty() || entry.name.size() > 0xffff) {
      return absl::InvalidArgumentError("zip: entry names must have 1 to 65,535 bytes");
    }
    if (!names.insert(entry.name).second) {
      return absl::InvalidArgumentError(
          absl::StrCat("zip: entry '", entry.name, "' appears twice"));
    }
    if (entry.data.size() >= kLimit) {
      return absl::InvalidArgumentError(absl::StrCat(
          "zip: entry '", entry.name, "' is over 4 GiB, which needs zip64 (unsupported)"));
    }
    std::string compressed;
    const std::string* payload = &entry.data;
    uint16_t method = kMethodStored;
    if (deflate) {
      absl::StatusOr<std::string> d = Deflate(entry.data, entry.name);
      if (!d.ok()) return d.status();
      compressed = std::move(*d);
      payload = &compressed;
      method = kMethodDeflated;
    }
    const uint32_t crc = Crc32(entry.data.data(), entry.data.size());
    const uint64_t offset = out.size();
    if (offset + payload->size() + kLocalHeaderSize + entry.name.size() >= kLimit) {
      return absl::InvalidArgumentError("zip: archive over 4 GiB needs zip64 (unsupported)");
    }
    const auto name_size = static_cast<uint16_t>(entry.name.size());
    // Version needed 2.0 (deflate), no flags.
    auto put_common = [&](ByteWriter& w) {
      w.PutRaw("\x14\x00", 2);  // version needed to extract: 2.0
      const uint16_t flags = 0;
      w.PutRaw(&flags, 2);
      w.PutRaw(&method, 2);
      w.PutRaw(&kDosTime, 2);
      w.PutRaw(&kDosDate, 2);
      w.PutU32(crc);
      w.PutU32(static_cast<uint32_t>(payload->size()));
      w.PutU32(static_cast<uint32_t>(entry.data.size()));
      w.PutRaw(&name_size, 2);
      w.PutRaw("\x00\x00", 2);  // extra field length
    };
    out.PutU32(kLocalHeaderSignature);
    put_common(out);
    out.PutRaw(entry.name.data(), entry.name.size());
    out.PutRaw(payload->data(), payload->size());

    central.PutU32(kCentralHeaderSignature);
    central.PutRaw("\x14\x03", 2);  // version made by: 2.0, Unix
    put_common(central);
    central.PutRaw("\x00\x00", 2);  // comment length
    central.PutRaw("\x00\x00", 2);  // disk number start
    central.PutRaw("\x00\x00", 2);  // internal attributes
    central.PutU32(0644u << 16);    // external attributes: Unix mode rw-r--r--
    central.PutU32(static_cast<uint32_t>(offset));
    central.PutRaw(entry.name.data(), entry.name.size());
  }
  const uint64_t cd_offset = out.size();
  if (cd_offset + central.size() >= kLimit) {
    return absl::InvalidArgumentError("zip: archive over 4 GiB needs zip64 (unsupported)");
  }
  const auto count = static_cast<uint16_t>(entries.size());
  out.PutRaw(central.bytes().data(), central.size());
  out.PutU32(kEndOfCentralDirSignature);
  out.PutRaw("\x00\x00\x00\x00", 4);  // this disk, disk of the central directory
  out.PutRaw(&count, 2);
  out.PutRaw(&count, 2);
  out.PutU32(static_cast<uint32_t>(central.size()));
  out.PutU32(static_cast<uint32_t>(cd_offset));
  out.PutRaw("\x00\x00", 2);  // comment length
  return out.Release();
}

}  // namespace smd::internal
