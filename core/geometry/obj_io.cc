#include "core/geometry/obj_io.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "core/geometry/internal/number_parse.h"
#include "core/util/file_util.h"

namespace smd {
namespace {

// Why not tinyobjloader: it accepts NaN coordinates and reports no line numbers, and
// smd's contract is a file:line error for every bad input.

absl::Status LineError(absl::string_view source, int line, absl::string_view problem) {
  return absl::InvalidArgumentError(absl::StrCat(source, ":", line, ": ", problem));
}

std::vector<absl::string_view> Tokens(absl::string_view line) {
  return absl::StrSplit(line, absl::ByAnyChar(" \t\r"), absl::SkipEmpty());
}

}  // namespace

absl::StatusOr<Mesh> ParseObj(absl::string_view text, absl::string_view source) {
  std::vector<float> positions;
  std::vector<int32_t> triangles;
  std::vector<int> triangle_line;  // source line of each triangle, for range errors
  int line_number = 0;
  std::vector<int64_t> polygon;
  for (absl::string_view line : absl::StrSplit(text, '\n')) {
    ++line_number;
    const size_t hash = line.find('#');
    if (hash != absl::string_view::npos) line = line.substr(0, hash);
    const std::vector<absl::string_view> tokens = Tokens(line);
    if (tokens.empty()) continue;
    const absl::string_view record = tokens[0];
    if (record == "v") {
      // "v x y z [w]" or "v x y z r g b" (colour extension): the first three are position.
      if (tokens.size() < 4) {
        return LineError(source, line_number, "vertex needs 3 coordinates");
      }
      for (int c = 1; c <= 3; ++c) {
        float value;
        if (!internal::ParseFloat(tokens[c], &value)) {
          return LineError(source, line_number,
                           absl::StrCat("malformed vertex coordinate '", tokens[c], "'"));
        }
        if (!std::isfinite(value)) {
          return LineError(source, line_number,
                           absl::StrCat("vertex coordinate is not finite ('", tokens[c], "')"));
        }
        positions.push_back(value);
      }
    } else if (record == "f") {
      if (tokens.size() < 4) {
        return LineError(source, line_number,
                         absl::StrCat("face has ", tokens.size() - 1,
                                      " vertices (at least 3 needed)"));
      }
      polygon.clear();
      const int64_t vertex_count = static_cast<int64_t>(positions.size() / 3);
      for (size_t i = 1; i < tokens.size(); ++i) {
        // "i", "i/t", "i//n", "i/t/n": only the position index matters.
        const absl::string_view index_token = tokens[i].substr(0, tokens[i].find('/'));
        int64_t index;
        if (!internal::ParseInt64(index_token, &index)) {
          return LineError(source, line_number,
                           absl::StrCat("malformed face index '", tokens[i], "'"));
        }
        if (index == 0) {
          return LineError(source, line_number, "face index 0 (OBJ indices start at 1)");
        }
        // Negative indices count back from the vertices read so far.
        const int64_t resolved = index > 0 ? index - 1 : vertex_count + index;
        if (resolved < 0) {
          return LineError(source, line_number,
                           absl::StrCat("relative face index ", index, " points before the "
                                        "first vertex (", vertex_count, " read so far)"));
        }
        // Faces are int32 (mesh.h); a larger index could only wrap to a wrong vertex.
        if (resolved > std::numeric_limits<int32_t>::max()) {
          return LineError(source, line_number,
                           absl::StrCat("face index ", index, " is out of range"));
        }
        for (int64_t previous : polygon) {
          if (previous == resolved) {
            return LineError(source, line_number,
                             absl::StrCat("face repeats vertex ", resolved + 1));
          }
        }
        polygon.push_back(resolved);
      }
      for (size_t i = 1; i + 1 < polygon.size(); ++i) {  // fan around the first vertex
        triangles.push_back(static_cast<int32_t>(polygon[0]));
        triangles.push_back(static_cast<int32_t>(polygon[i]));
        triangles.push_back(static_cast<int32_t>(polygon[i + 1]));
        triangle_line.push_back(line_number);
      }
    }
    // vt, vn, vp, g, o, s, l, usemtl, mtllib, ...: not geometry smd uses.
  }

  Mesh mesh;
  const int64_t n = static_cast<int64_t>(positions.size() / 3);
  if (n == 0) return absl::InvalidArgumentError(absl::StrCat(source, ": empty mesh (no vertices)"));
  if (triangles.empty()) return absl::InvalidArgumentError(absl::StrCat(source, ": empty mesh (no faces)"));
  // Positive indices may refer forward, so the range check waits for the last vertex.
  for (size_t t = 0; t < triangles.size(); ++t) {
    if (triangles[t] >= n) {
      return LineError(source, triangle_line[t / 3],
                       absl::StrCat("face index ", triangles[t] + 1, " out of range (file has ",
                                    n, " vertices)"));
    }
  }
  mesh.vertices = Eigen::Map<const Vertices>(positions.data(), n, 3);
  mesh.faces = Eigen::Map<const Faces>(triangles.data(),
                                       static_cast<Eigen::Index>(triangles.size() / 3), 3);
  return mesh;
}

absl::StatusOr<Mesh> ReadObj(const std::string& path) {
  absl::StatusOr<std::string> text = ReadFileToString(path);
  if (!text.ok()) return text.status();
  return ParseObj(*text, path);
}

std::string FormatObj(const Mesh& mesh) {
  std::string out;
  out.reserve(static_cast<size_t>(mesh.num_vertices()) * 40 +
              static_cast<size_t>(mesh.num_faces()) * 24);
  absl::StrAppend(&out, "# written by smd: ", mesh.num_vertices(), " vertices, ",
                  mesh.num_faces(), " triangles\n");
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    absl::StrAppendFormat(&out, "v %.9g %.9g %.9g\n", mesh.vertices(v, 0),
                          mesh.vertices(v, 1), mesh.vertices(v, 2));
  }
  for (int f = 0; f < mesh.num_faces(); ++f) {
    absl::StrAppend(&out, "f ", mesh.faces(f, 0) + 1, " ", mesh.faces(f, 1) + 1, " ",
                    mesh.faces(f, 2) + 1, "\n");
  }
  return out;
}

absl::Status WriteObj(const std::string& path, const Mesh& mesh) {
  return WriteFileAtomically(path, FormatObj(mesh));
}

}  // namespace smd
