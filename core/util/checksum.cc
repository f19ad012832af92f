#include "core/util/checksum.h"

#include <zlib.h>

#include <algorithm>

namespace smd {

uint32_t Crc32(const void* data, size_t size, uint32_t previous) {
  // zlib takes a uInt length; feed it in chunks so files over 4 GiB work too.
  const auto* bytes = static_cast<const Bytef*>(data);
  uLong crc = previous;
  while (size > 0) {
    const size_t chunk = std::min<size_t>(size, 1u << 30);
    crc = crc32(crc, bytes, static_cast<uInt>(chunk));
    bytes += chunk;
    size -= chunk;
  }
  return static_cast<uint32_t>(crc);
}

}  // namespace smd
