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
#include "core/geometry/mesh.h"

namespace smd {

using VertexGroups = std::map<std::string, std::vector<int>>;  // name -> ascending indices

// INVALID_ARGUMENT naming the file and group if the JSON is malformed or a range is not
// a pair of non-negative integers with first <= last.
absl::StatusOr<VertexGroups> ParseVertexGroups(const std::string& json_text,
                                               const std::string& source);
absl::StatusOr<VertexGroups> ReadVertexGroups(const std::string& path);

// Reads the mesh at `mesh_path` (.obj or .ply) and keeps only the vertex group `group`
// of the groups file, faces re-indexed (see submesh.h). NOT_FOUND naming the groups file
// if it has no such group.
//
//   ReadMeshGroup(".../3dobjs/base.obj", ".../basemesh_vertex_groups.json", "body")
absl::StatusOr<Mesh> ReadMeshGroup(const std::string& mesh_path, const std::string& groups_path,
                                   const std::string& group);

}  // namespace smd

#endif  // SMD_CORE_GEOMETRY_VERTEX_GROUPS_H_
