// Helpers shared by the SMPL-family and MakeHuman importers: left/right correspondences
// and a content hash for model ids. Private to core/body.
//
//   std::vector<int> vm = MirrorVerticesByReflection(v_template, /*tolerance=*/1e-4f);
//   std::vector<int> jm = MirrorJointsByName(names, {{"left_", "right_"}});
#ifndef SMD_CORE_BODY_INTERNAL_IMPORT_UTIL_H_
#define SMD_CORE_BODY_INTERNAL_IMPORT_UTIL_H_

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/string_view.h"
#include "core/geometry/mesh.h"

namespace smd::internal {

// For every vertex, the vertex nearest to its reflection (x -> -x), if one lies within
// `tolerance` (same units as `vertices`). Returns the map only if every vertex has a
// partner and the map is an involution; otherwise an empty vector. O(N log N + N w) with
// w the number of vertices within `tolerance` in y.
std::vector<int> MirrorVerticesByReflection(const Vertices& vertices, float tolerance);

// True if `map` has `size` entries in range and map[map[i]] == i.
bool IsInvolution(const std::vector<int>& map, int size);

// Largest |mirror(v) - reflect(v)| over all vertices. REQUIRES: map is [N], in range.
double MirrorError(const Vertices& vertices, const std::vector<int>& map);

// Joint j's partner is the joint named with each `pairs` prefix (or substring) swapped
// (e.g. "left_hip" <-> "right_hip", "LeftUpLeg" <-> "RightUpLeg"); names with neither stay
// put. Empty if some partner is missing or the result is not an involution.
std::vector<int> MirrorJointsByName(
    const std::vector<std::string>& names,
    const std::vector<std::pair<std::string, std::string>>& pairs);

// 64-bit FNV-1a, continued from `seed`, as 16 lowercase hex digits via HashHex.
uint64_t Fnv1a64(absl::string_view bytes, uint64_t seed = 0xcbf29ce484222325ull);
std::string HashHex(uint64_t hash);

}  // namespace smd::internal

#endif  // SMD_CORE_BODY_INTERNAL_IMPORT_UTIL_H_
