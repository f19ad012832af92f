#include "core/body/internal/import_util.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "absl/strings/str_format.h"

namespace smd::internal {

std::vector<int> MirrorVerticesByReflection(const Vertices& vertices, float tolerance) {
  const int n = static_cast<int>(vertices.rows());
  // Sort by y (reflection keeps y), then search only the slab |y' - y| <= tolerance.
  std::vector<int> by_y(n);
  for (int i = 0; i < n; ++i) by_y[i] = i;
  std::sort(by_y.begin(), by_y.end(),
            [&](int a, int b) { return vertices(a, 1) < vertices(b, 1); });
  std::vector<float> ys(n);
  for (int i = 0; i < n; ++i) ys[i] = vertices(by_y[i], 1);
  const double tol2 = static_cast<double>(tolerance) * tolerance;
  std::vector<int> map(n, -1);
  for (int v = 0; v < n; ++v) {
    const double px = -vertices(v, 0), py = vertices(v, 1), pz = vertices(v, 2);
    auto it = std::lower_bound(ys.begin(), ys.end(), static_cast<float>(py - tolerance));
    double best = std::numeric_limits<double>::infinity();
    for (size_t k = it - ys.begin(); k < ys.size() && ys[k] <= py + tolerance; ++k) {
      const int u = by_y[k];
      const double dx = vertices(u, 0) - px, dy = vertices(u, 1) - py, dz = vertices(u, 2) - pz;
      const double d2 = dx * dx + dy * dy + dz * dz;
      if (d2 <= tol2 && d2 < best) {
        best = d2;
        map[v] = u;
      }
    }
    if (map[v] < 0) return {};
  }
  if (!IsInvolution(map, n)) return {};
  return map;
}

bool IsInvolution(const std::vector<int>& map, int size) {
  if (static_cast<int>(map.size()) != size) return false;
  for (int i = 0; i < size; ++i) {
    if (map[i] < 0 || map[i] >= size) return false;
  }
  for (int i = 0; i < size; ++i) {
    if (map[map[i]] != i) return false;
  }
  return true;
}

double MirrorError(const Vertices& vertices, const std::vector<int>& map) {
  double worst = 0;
  for (int v = 0; v < static_cast<int>(map.size()); ++v) {
    const int u = map[v];
    const double dx = vertices(u, 0) + vertices(v, 0);
    const double dy = vertices(u, 1) - vertices(v, 1);
    const double dz = vertices(u, 2) - vertices(v, 2);
    worst = std::max(worst, std::sqrt(dx * dx + dy * dy + dz * dz));
  }
  return worst;
}

std::vector<int> MirrorJointsByName(
    const std::vector<std::string>& names,
    const std::vector<std::pair<std::string, std::string>>& pairs) {
  std::map<std::string, int> index;
  for (int j = 0; j < static_cast<int>(names.size()); ++j) index[names[j]] = j;
  std::vector<int> map(names.size());
  for (int j = 0; j < static_cast<int>(names.size()); ++j) {
    std::string partner = names[j];
    for (const auto& [a, b] : pairs) {
      size_t pos;
      if ((pos = partner.find(a)) != std::string::npos) {
        partner.replace(pos, a.size(), b);
        break;
      }
      if ((pos = partner.find(b)) != std::string::npos) {
        partner.replace(pos, b.size(), a);
        break;
      }
    }
    auto it = index.find(partner);
    if (it == index.end()) return {};
    map[j] = it->second;
  }
  if (!IsInvolution(map, static_cast<int>(names.size()))) return {};
  return map;
}

uint64_t Fnv1a64(absl::string_view bytes, uint64_t seed) {
  uint64_t h = seed;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  return h;
}

std::string HashHex(uint64_t hash) { return absl::StrFormat("%016x", hash); }

}  // namespace smd::internal
