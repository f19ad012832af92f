// Named vertex groups as MakeHuman stores them: a JSON object mapping each group name to
// a list of inclusive [first, last] index ranges.
//
//   SMD_ASSIGN_OR_RETURN(VertexGroups groups,
//                        ReadVertexGroups(".../basemesh_vertex_groups.json"));
//   const std::vector<int>& body = groups.at("body");   // 0..13379
#ifndef SMD_CORE_GEOMETRY_VERTEX_GROUPS_H_
#define SMD_CORE_GEOMETRY_VERTEX_GROUPS_H_

#include <map>
#include <string>
#include <vector>

#include "absl/status/statusor.h"

namespace smd {

using VertexGroups = std::map<std::string, std::vector<int>>;  // name -> ascending indices

// INVALID_ARGUMENT naming the file and group if the JSON is malformed or a range is not
// a pair of non-negative integers with first <= last.
absl::StatusOr<VertexGroups> ParseVertexGroups(const std::string& json_text,
                                               const std::string& source);
absl::StatusOr<VertexGroups> ReadVertexGroups(const std::string& path);

}  // namespace smd

#endif  // SMD_CORE_GEOMETRY_VERTEX_GROUPS_H_
