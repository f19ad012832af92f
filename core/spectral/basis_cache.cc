#include "core/spectral/basis_cache.h"

#include <charconv>
#include <filesystem>
#include <optional>

#include "absl/strings/match.h"
#include "absl/strings/str_format.h"
#include "core/geometry/topology.h"
#include "core/spectral/basis_file.h"
#include "core/util/status_macros.h"
#include "spdlog/spdlog.h"

namespace smd {

std::string BasisCache::PathFor(uint64_t topology_hash, int k) const {
  return absl::StrFormat("%s/%016x-k%d.smdbasis", directory_, topology_hash, k);
}

absl::StatusOr<SpectralBasis> BasisCache::GetOrCompute(const Mesh& mesh,
                                                       const EigenSolverOptions& options,
                                                       bool* from_cache) const {
  namespace fs = std::filesystem;
  if (from_cache != nullptr) *from_cache = false;
  SMD_RETURN_IF_ERROR(ValidateMesh(mesh, "basis cache mesh"));
  const uint64_t hash = TopologyHash(mesh.faces, mesh.num_vertices());
  const std::string prefix = absl::StrFormat("%016x-k", hash);

  // The smallest cached k' >= k.
  std::optional<int> best;
  std::error_code ec;
  if (fs::is_directory(directory_, ec)) {
    for (const fs::directory_entry& entry : fs::directory_iterator(directory_, ec)) {
      const std::string name = entry.path().filename().string();
      if (!absl::StartsWith(name, prefix) || !absl::EndsWith(name, ".smdbasis")) continue;
      const std::string digits = name.substr(prefix.size(), name.size() - prefix.size() - 9);
      int cached_k = 0;
      const auto [end, err] = std::from_chars(digits.data(), digits.data() + digits.size(), cached_k);
      if (err != std::errc() || end != digits.data() + digits.size()) continue;
      if (cached_k >= options.k && (!best || cached_k < *best)) best = cached_k;
    }
  }
  if (best) {
    absl::StatusOr<SpectralBasis> cached = LoadSpectralBasis(PathFor(hash, *best), hash);
    if (cached.ok()) {
      if (from_cache != nullptr) *from_cache = true;
      return cached->k() == options.k ? *std::move(cached) : cached->Truncated(options.k);
    }
    spdlog::warn("basis cache: ignoring unreadable entry: {}", cached.status().ToString());
  }
  SMD_ASSIGN_OR_RETURN(SpectralBasis basis, ComputeSpectralBasis(mesh, options));
  const absl::Status saved = SaveSpectralBasis(basis, PathFor(hash, options.k));
  if (!saved.ok()) spdlog::warn("basis cache: could not store basis: {}", saved.ToString());
  return basis;
}

}  // namespace smd
