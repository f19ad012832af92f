// CRC-32 (zlib's polynomial) over byte ranges: the checksum of every smd binary file.
//
//   uint32_t crc = Crc32(data.data(), data.size());
//   crc = Crc32(more.data(), more.size(), crc);   // continue over a second range
#ifndef SMD_CORE_UTIL_CHECKSUM_H_
#define SMD_CORE_UTIL_CHECKSUM_H_

#include <cstddef>
#include <cstdint>

namespace smd {

// Returns the CRC-32 of `size` bytes at `data`, continuing from `previous` (0 to start).
uint32_t Crc32(const void* data, size_t size, uint32_t previous = 0);

}  // namespace smd

#endif  // SMD_CORE_UTIL_CHECKSUM_H_
