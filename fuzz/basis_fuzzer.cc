// Fuzzes the spectral basis file decoder (core/spectral/basis_file.h). The first input
// byte picks whether the trailing CRC-32 is fixed up (fuzz_util.h: BinaryInput), so the
// fuzzer reaches the header and size checks behind the checksum. Decoded bases must have
// the sizes their header claims and re-encode to the same bytes.
#include <cstdint>

#include "core/spectral/basis_file.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes = smd::fuzz::BinaryInput(data, size);
  absl::StatusOr<smd::SpectralBasis> basis = smd::DecodeSpectralBasis(bytes, "fuzz.smdbasis");
  if (!basis.ok()) return 0;
  SMD_FUZZ_CHECK(basis->vectors.rows() == basis->num_vertices, "N rows");
  SMD_FUZZ_CHECK(basis->vectors.cols() == basis->k() && basis->k() >= 1, "k columns");
  SMD_FUZZ_CHECK(smd::EncodeSpectralBasis(*basis) == bytes, "decode -> encode is the identity");
  // With the expected hash given, a match decodes and a mismatch is refused.
  SMD_FUZZ_CHECK(smd::DecodeSpectralBasis(bytes, "fuzz.smdbasis", basis->topology_hash).ok(),
                 "matching topology hash");
  SMD_FUZZ_CHECK(!smd::DecodeSpectralBasis(bytes, "fuzz.smdbasis", ~basis->topology_hash).ok(),
                 "mismatching topology hash");
  return 0;
}
