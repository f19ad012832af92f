#include "core/geometry/vertex_groups.h"

#include <algorithm>

#include <nlohmann/json.hpp>

#include "absl/strings/str_cat.h"
#include "core/geometry/mesh_io.h"
#include "core/geometry/submesh.h"
#include "core/util/file_util.h"
#include "core/util/status_macros.h"

namespace smd {

absl::StatusOr<VertexGroups> ParseVertexGroups(const std::string& json_text,
                                               const std::string& source) {
  nlohmann::json doc = nlohmann::json::parse(json_text, nullptr, /*allow_exceptions=*/false);
  if (doc.is_discarded() || !doc.is_object()) {
    return absl::InvalidArgumentError(
        absl::StrCat(source, ": not a JSON object of vertex groups"));
  }
  VertexGroups groups;
  for (const auto& [name, ranges] : doc.items()) {
    if (!ranges.is_array()) {
      return absl::InvalidArgumentError(
          absl::StrCat(source, ": group '", name, "' is not a list of ranges"));
    }
    std::vector<int>& indices = groups[name];
    for (const auto& range : ranges) {
      if (!range.is_array() || range.size() != 2 || !range[0].is_number_integer() ||
          !range[1].is_number_integer() || range[0].get<int64_t>() < 0 ||
          range[0].get<int64_t>() > range[1].get<int64_t>()) {
        return absl::InvalidArgumentError(absl::StrCat(
            source, ": group '", name, "' has a range that is not [first, last]: ", range.dump()));
      }
      for (int64_t i = range[0].get<int64_t>(); i <= range[1].get<int64_t>(); ++i) {
        indices.push_back(static_cast<int>(i));
      }
    }
    std::sort(indices.begin(), indices.end());
    indices.erase(std::unique(indices.begin(), indices.end()), indices.end());
  }
  return groups;
}

absl::StatusOr<VertexGroups> ReadVertexGroups(const std::string& path) {
  absl::StatusOr<std::string> text = ReadFileToString(path);
  if (!text.ok()) return text.status();
  return ParseVertexGroups(*text, path);
}

absl::StatusOr<Mesh> ReadMeshGroup(const std::string& mesh_path, const std::string& groups_path,
                                   const std::string& group) {
  SMD_ASSIGN_OR_RETURN(Mesh mesh, ReadMesh(mesh_path));
  SMD_ASSIGN_OR_RETURN(VertexGroups groups, ReadVertexGroups(groups_path));
  const auto it = groups.find(group);
  if (it == groups.end()) {
    return absl::NotFoundError(absl::StrCat(groups_path, ": no vertex group '", group, "'"));
  }
  SMD_ASSIGN_OR_RETURN(SubMesh sub, SelectVertices(mesh, it->second));
  return std::move(sub.mesh);
}

}  // namespace smd
