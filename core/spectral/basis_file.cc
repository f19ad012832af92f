#include "core/spectral/basis_file.h"

#include <cstring>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/util/byte_io.h"
#include "core/util/checksum.h"
#include "core/util/file_util.h"
#include "core/util/status_macros.h"

namespace smd {
namespace {

constexpr char kMagic[8] = {'S', 'M', 'D', 'B', 'A', 'S', 'I', 'S'};

}  // namespace

std::string EncodeSpectralBasis(const SpectralBasis& basis) {
  ByteWriter w;
  w.PutRaw(kMagic, sizeof kMagic);
  w.PutU32(kBasisFormatVersion);
  w.PutU32(static_cast<uint32_t>(basis.num_vertices));
  w.PutU32(static_cast<uint32_t>(basis.k()));
  w.PutU64(basis.topology_hash);
  w.PutArray(basis.eigenvalues.data(), static_cast<size_t>(basis.eigenvalues.size()));
  w.PutArray(basis.vectors.data(), static_cast<size_t>(basis.vectors.size()));
  const uint32_t crc = Crc32(w.bytes().data(), w.size());
  w.PutU32(crc);
  return w.Release();
}

absl::StatusOr<SpectralBasis> DecodeSpectralBasis(absl::string_view bytes,
                                                  const std::string& source,
                                                  std::optional<uint64_t> expected_topology_hash) {
  if (bytes.size() < sizeof kMagic || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0) {
    return absl::DataLossError(absl::StrCat(source, ": not an smd spectral basis file (bad magic)"));
  }
  if (bytes.size() < sizeof kMagic + 4) {
    return absl::DataLossError(absl::StrCat(source, ": truncated basis file"));
  }
  // Checksum first: every later field is then trustworthy.
  uint32_t stored_crc;
  std::memcpy(&stored_crc, bytes.data() + bytes.size() - 4, 4);
  const uint32_t crc = Crc32(bytes.data(), bytes.size() - 4);
  if (crc != stored_crc) {
    return absl::DataLossError(absl::StrFormat(
        "%s: checksum mismatch (stored %08x, computed %08x): the file is corrupted", source,
        stored_crc, crc));
  }
  ByteReader r(bytes.substr(0, bytes.size() - 4), source);
  char magic[8];
  SMD_RETURN_IF_ERROR(r.GetArray("magic", magic, 8));
  SMD_ASSIGN_OR_RETURN(uint32_t version, r.GetU32("version"));
  if (version != kBasisFormatVersion) {
    return absl::DataLossError(absl::StrCat(source, ": basis format version ", version,
                                            " is not supported (this build reads ",
                                            kBasisFormatVersion, ")"));
  }
  SMD_ASSIGN_OR_RETURN(uint32_t n, r.GetU32("vertex count"));
  SMD_ASSIGN_OR_RETURN(uint32_t k, r.GetU32("k"));
  SMD_ASSIGN_OR_RETURN(uint64_t hash, r.GetU64("topology hash"));
  if (n == 0 || k == 0 || k > n) {
    return absl::DataLossError(absl::StrCat(source, ": invalid sizes N = ", n, ", k = ", k));
  }
  const uint64_t payload = uint64_t{k} * 8 + uint64_t{n} * k * 4;
  if (r.remaining() != payload) {
    return absl::DataLossError(absl::StrCat(source, ": size mismatch: header says N = ", n,
                                            ", k = ", k, " (", payload, " bytes) but ",
                                            r.remaining(), " bytes follow"));
  }
  if (expected_topology_hash.has_value() && *expected_topology_hash != hash) {
    return absl::FailedPreconditionError(absl::StrFormat(
        "%s: basis is for topology %016x, not the mesh's %016x", source, hash,
        *expected_topology_hash));
  }
  SpectralBasis basis;
  basis.num_vertices = static_cast<int>(n);
  basis.topology_hash = hash;
  basis.eigenvalues.resize(k);
  basis.vectors.resize(n, k);
  SMD_RETURN_IF_ERROR(r.GetArray("eigenvalues", basis.eigenvalues.data(), k));
  SMD_RETURN_IF_ERROR(r.GetArray("eigenvectors", basis.vectors.data(), size_t{n} * k));
  return basis;
}

absl::Status SaveSpectralBasis(const SpectralBasis& basis, const std::string& path) {
  return WriteFileAtomically(path, EncodeSpectralBasis(basis));
}

absl::StatusOr<SpectralBasis> LoadSpectralBasis(const std::string& path,
                                                std::optional<uint64_t> expected_topology_hash) {
  SMD_ASSIGN_OR_RETURN(std::string bytes, ReadFileToString(path));
  return DecodeSpectralBasis(bytes, path, expected_topology_hash);
}

}  // namespace smd
