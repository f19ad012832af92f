// Helpers shared by the fuzz targets (fuzz/*_fuzzer.cc).
//
//   SMD_FUZZ_CHECK(mesh->num_faces() > 0, "a parsed mesh has faces");
//   std::string bytes = WithCrc32(payload);   // so mutations get past the checksum
//   std::string file = InArrayFileEnvelope(kModelBundleMagic, kModelBundleVersion, payload);
//
// A failed SMD_FUZZ_CHECK is a finding: the parser accepted input that breaks its own
// header contract. It prints the message and aborts, which libFuzzer records as a crash.
#ifndef SMD_FUZZ_FUZZ_UTIL_H_
#define SMD_FUZZ_FUZZ_UTIL_H_

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include <unistd.h>

#include "absl/strings/string_view.h"
#include "core/util/byte_io.h"
#include "core/util/checksum.h"

#define SMD_FUZZ_CHECK(cond, what)                                                    \
  do {                                                                                \
    if (!(cond)) {                                                                    \
      std::fprintf(stderr, "%s:%d: fuzz check failed: %s (%s)\n", __FILE__, __LINE__, \
                   #cond, what);                                                      \
      std::abort();                                                                   \
    }                                                                                 \
  } while (0)

namespace smd::fuzz {

inline absl::string_view AsText(const uint8_t* data, size_t size) {
  return absl::string_view(reinterpret_cast<const char*>(data), size);
}

// `bytes` with its last four bytes replaced by the little-endian CRC-32 of the rest (the
// trailer of smd's binary formats); unchanged if shorter than 4 bytes. Lets the fuzzer
// reach the fields behind the checksum, which random mutations would otherwise never pass.
inline std::string WithCrc32(absl::string_view bytes) {
  std::string out(bytes);
  if (out.size() < 4) return out;
  const uint32_t crc = Crc32(out.data(), out.size() - 4);
  std::memcpy(&out[out.size() - 4], &crc, 4);  // little-endian hosts (x86, ARM)
  return out;
}

// Fuzz inputs of the binary formats start with one mode byte: odd = fix the trailing
// CRC-32 of the rest (exercise the fields behind it), even = take the rest as it is
// (exercise the checksum and magic checks themselves). Returns the bytes to parse.
inline std::string BinaryInput(const uint8_t* data, size_t size) {
  if (size == 0) return std::string();
  absl::string_view rest = AsText(data + 1, size - 1);
  return (data[0] & 1) ? WithCrc32(rest) : std::string(rest);
}

// `payload` in the envelope of an array file (core/util/array_file.h: magic, version,
// payload size, payload, CRC-32 of all before it), so that mutations of the payload reach
// the arrays and the loader's consistency checks.
inline std::string InArrayFileEnvelope(absl::string_view magic, uint32_t version, absl::string_view payload) {
  ByteWriter w;
  w.PutRaw(magic.data(), magic.size());
  w.PutU32(version);
  w.PutU64(payload.size());
  w.PutRaw(payload.data(), payload.size());
  w.PutU32(Crc32(w.bytes().data(), w.size()));
  return w.Release();
}

// This process's temporary file for loaders that take a path: $TMPDIR (or /tmp)/smd-TAG-PID.bin.
inline std::string TempFilePath(absl::string_view tag) {
  const char* dir = std::getenv("TMPDIR");
  return std::string(dir != nullptr ? dir : "/tmp") + "/smd-" + std::string(tag) + "-" + std::to_string(getpid()) +
         ".bin";
}

}  // namespace smd::fuzz

#endif  // SMD_FUZZ_FUZZ_UTIL_H_
