// Fuzzes the .npz parser (core/util/npz.h: the zip container, then each entry as .npy):
// any bytes either fail with a Status or give arrays whose data match their shapes, and
// that survive FormatNpz -> ParseNpz, stored and deflated.
#include <cstdint>

#include "core/util/npz.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  absl::StatusOr<smd::NpzArrays> arrays = smd::ParseNpz(smd::fuzz::AsText(data, size), "fuzz.npz");
  if (!arrays.ok()) return 0;
  for (const auto& [name, a] : *arrays) {
    SMD_FUZZ_CHECK(a.data.size() == static_cast<size_t>(a.num_elements()) * a.item_size(),
                   "data size matches the shape");
  }
  for (bool compress : {false, true}) {
    absl::StatusOr<std::string> bytes = smd::FormatNpz(*arrays, compress);
    if (!bytes.ok()) continue;  // e.g. an empty entry name, which FormatNpz refuses
    absl::StatusOr<smd::NpzArrays> again = smd::ParseNpz(*bytes, "formatted.npz");
    SMD_FUZZ_CHECK(again.ok(), "FormatNpz output parses");
    SMD_FUZZ_CHECK(again->size() == arrays->size(), "FormatNpz -> ParseNpz keeps the entries");
  }
  return 0;
}
