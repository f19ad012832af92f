// The spectral basis file (.smdbasis), little-endian:
//
//   offset  field
//   0       magic "SMDBASIS" (8 bytes)
//   8       u32 format version (1)
//   12      u32 N (vertices)      16  u32 k      20  u64 topology hash
//   28      f64[k] eigenvalues, ascending
//   ..      f32[N * k] eigenvectors, one column (N values) after another
//   end-4   u32 CRC-32 of every byte before it
//
//   SMD_RETURN_IF_ERROR(SaveSpectralBasis(basis, "body.smdbasis"));
//   SMD_ASSIGN_OR_RETURN(SpectralBasis b, LoadSpectralBasis("body.smdbasis", hash));
#ifndef SMD_CORE_SPECTRAL_BASIS_FILE_H_
#define SMD_CORE_SPECTRAL_BASIS_FILE_H_

#include <cstdint>
#include <optional>
#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/spectral/spectral_basis.h"

namespace smd {

inline constexpr uint32_t kBasisFormatVersion = 1;

std::string EncodeSpectralBasis(const SpectralBasis& basis);

// DATA_LOSS naming `source` if the bytes are truncated, have the wrong magic, version or
// sizes, or fail the checksum; FAILED_PRECONDITION if `expected_topology_hash` is given
// and differs from the file's.
absl::StatusOr<SpectralBasis> DecodeSpectralBasis(
    absl::string_view bytes, const std::string& source,
    std::optional<uint64_t> expected_topology_hash = std::nullopt);

// Writes atomically.
absl::Status SaveSpectralBasis(const SpectralBasis& basis, const std::string& path);

absl::StatusOr<SpectralBasis> LoadSpectralBasis(
    const std::string& path, std::optional<uint64_t> expected_topology_hash = std::nullopt);

}  // namespace smd

#endif  // SMD_CORE_SPECTRAL_BASIS_FILE_H_
