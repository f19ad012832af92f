#include "core/geometry/mesh_io.h"

#include <filesystem>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "core/geometry/obj_io.h"

namespace smd {
namespace {

std::string Extension(const std::string& path) {
  return absl::AsciiStrToLower(std::filesystem::path(path).extension().string());
}

}  // namespace

absl::StatusOr<Mesh> ReadMesh(const std::string& path) {
  const std::string ext = Extension(path);
  if (ext == ".obj") return ReadObj(path);
  if (ext == ".ply") return ReadPly(path);
  return absl::InvalidArgumentError(
      absl::StrCat(path, ": unsupported mesh format '", ext, "' (use .obj or .ply)"));
}

absl::Status WriteMesh(const std::string& path, const Mesh& mesh, const VertexColors* colors) {
  const std::string ext = Extension(path);
  if (ext == ".obj") {
    if (colors != nullptr) {
      return absl::InvalidArgumentError(
          absl::StrCat(path, ": vertex colours need a .ply file"));
    }
    return WriteObj(path, mesh);
  }
  if (ext == ".ply") return WritePly(path, mesh, {.binary = true, .colors = colors});
  return absl::InvalidArgumentError(
      absl::StrCat(path, ": unsupported mesh format '", ext, "' (use .obj or .ply)"));
}

}  // namespace smd
