// Fuzzes the .npy parser (core/util/npz.h): any bytes either fail with a Status or give an
// array whose data holds exactly num_elements() * item_size() bytes, converts to every
// element type, and survives FormatNpy -> ParseNpy.
#include <cstdint>

#include "core/util/npz.h"
#include "fuzz/fuzz_util.h"

namespace {

void CheckArray(const smd::NpyArray& a) {
  SMD_FUZZ_CHECK(a.num_elements() >= 0, "element count");
  SMD_FUZZ_CHECK(a.data.size() == static_cast<size_t>(a.num_elements()) * a.item_size(),
                 "data size matches the shape");
  if (a.dtype == smd::NpyDtype::kUnicode) {
    SMD_FUZZ_CHECK(a.ToStrings().size() == static_cast<size_t>(a.num_elements()), "strings");
  } else {
    SMD_FUZZ_CHECK(a.ToDouble().size() == static_cast<size_t>(a.num_elements()), "ToDouble");
    SMD_FUZZ_CHECK(a.ToFloat().size() == static_cast<size_t>(a.num_elements()), "ToFloat");
    SMD_FUZZ_CHECK(a.ToInt64().size() == static_cast<size_t>(a.num_elements()), "ToInt64");
  }
  absl::StatusOr<smd::NpyArray> again = smd::ParseNpy(smd::FormatNpy(a), "formatted.npy");
  SMD_FUZZ_CHECK(again.ok(), "FormatNpy output parses");
  SMD_FUZZ_CHECK(again->shape == a.shape && again->data == a.data && again->dtype == a.dtype,
                 "FormatNpy -> ParseNpy keeps the array");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  absl::StatusOr<smd::NpyArray> array = smd::ParseNpy(smd::fuzz::AsText(data, size), "fuzz.npy");
  if (array.ok()) CheckArray(*array);
  return 0;
}
