#include "core/geometry/ply_io.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "core/geometry/internal/number_parse.h"
#include "core/util/file_util.h"

namespace smd {
namespace {

enum class PlyType { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

std::optional<PlyType> TypeFromName(absl::string_view name) {
  if (name == "char" || name == "int8") return PlyType::kInt8;
  if (name == "uchar" || name == "uint8") return PlyType::kUint8;
  if (name == "short" || name == "int16") return PlyType::kInt16;
  if (name == "ushort" || name == "uint16") return PlyType::kUint16;
  if (name == "int" || name == "int32") return PlyType::kInt32;
  if (name == "uint" || name == "uint32") return PlyType::kUint32;
  if (name == "float" || name == "float32") return PlyType::kFloat32;
  if (name == "double" || name == "float64") return PlyType::kFloat64;
  return std::nullopt;
}

size_t TypeSize(PlyType t) {
  switch (t) {
    case PlyType::kInt8: case PlyType::kUint8: return 1;
    case PlyType::kInt16: case PlyType::kUint16: return 2;
    case PlyType::kInt32: case PlyType::kUint32: case PlyType::kFloat32: return 4;
    case PlyType::kFloat64: return 8;
  }
  return 0;
}

struct Property {
  std::string name;
  PlyType type;                       // item type for lists
  std::optional<PlyType> count_type;  // set for list properties
};

struct Element {
  std::string name;
  int64_t count = 0;
  std::vector<Property> properties;
};

// Reads values of an element body, ASCII or binary; positions are kept for errors.
class BodyReader {
 public:
  BodyReader(absl::string_view body, bool binary, int first_line, absl::string_view source)
      : body_(body), binary_(binary), line_(first_line), source_(source) {}

  // Reads one value of type `t` as a double; `what` names it in errors.
  absl::Status Read(PlyType t, absl::string_view what, double* out) {
    return binary_ ? ReadBinary(t, what, out) : ReadAscii(what, out);
  }
  // ASCII: every element sits on its own line.
  absl::Status EndElement(absl::string_view what) {
    if (binary_) return absl::OkStatus();
    while (pos_ < body_.size() && (body_[pos_] == ' ' || body_[pos_] == '\t' || body_[pos_] == '\r')) ++pos_;
    if (pos_ < body_.size() && body_[pos_] != '\n') {
      return Error(absl::StrCat(what, ": unexpected extra values on the line"));
    }
    if (pos_ < body_.size()) { ++pos_; ++line_; }
    return absl::OkStatus();
  }
  absl::Status Error(absl::string_view problem) const {
    if (binary_) {
      return absl::InvalidArgumentError(
          absl::StrCat(source_, ": byte ", pos_, " of the body: ", problem));
    }
    return absl::InvalidArgumentError(absl::StrCat(source_, ":", line_, ": ", problem));
  }

 private:
  absl::Status ReadAscii(absl::string_view what, double* out) {
    while (pos_ < body_.size() && (body_[pos_] == ' ' || body_[pos_] == '\t' || body_[pos_] == '\r')) ++pos_;
    if (pos_ >= body_.size() || body_[pos_] == '\n') {
      return Error(absl::StrCat(what, ": missing value (line ends early)"));
    }
    size_t end = pos_;
    while (end < body_.size() && body_[end] != ' ' && body_[end] != '\t' &&
           body_[end] != '\r' && body_[end] != '\n') ++end;
    const absl::string_view token = body_.substr(pos_, end - pos_);
    if (!internal::ParseDouble(token, out)) {
      return Error(absl::StrCat(what, ": malformed number '", token, "'"));
    }
    pos_ = end;
    return absl::OkStatus();
  }
  absl::Status ReadBinary(PlyType t, absl::string_view what, double* out) {
    const size_t size = TypeSize(t);
    if (pos_ + size > body_.size()) return Error(absl::StrCat(what, ": file is truncated"));
    const char* p = body_.data() + pos_;
    pos_ += size;
    switch (t) {
      case PlyType::kInt8: { int8_t v; std::memcpy(&v, p, 1); *out = v; break; }
      case PlyType::kUint8: { uint8_t v; std::memcpy(&v, p, 1); *out = v; break; }
      case PlyType::kInt16: { int16_t v; std::memcpy(&v, p, 2); *out = v; break; }
      case PlyType::kUint16: { uint16_t v; std::memcpy(&v, p, 2); *out = v; break; }
      case PlyType::kInt32: { int32_t v; std::memcpy(&v, p, 4); *out = v; break; }
      case PlyType::kUint32: { uint32_t v; std::memcpy(&v, p, 4); *out = v; break; }
      case PlyType::kFloat32: { float v; std::memcpy(&v, p, 4); *out = v; break; }
      case PlyType::kFloat64: { std::memcpy(out, p, 8); break; }
    }
    return absl::OkStatus();
  }

  absl::string_view body_;
  bool binary_;
  size_t pos_ = 0;
  int line_;
  absl::string_view source_;
};

}  // namespace

absl::StatusOr<Mesh> ParsePly(absl::string_view bytes, absl::string_view source) {
  auto header_error = [&](int line, absl::string_view problem) {
    return absl::InvalidArgumentError(absl::StrCat(source, ":", line, ": ", problem));
  };
  if (bytes.substr(0, 3) != "ply") return header_error(1, "not a PLY file (missing 'ply' magic)");
  const size_t end_header = bytes.find("end_header");
  if (end_header == absl::string_view::npos) return header_error(1, "PLY header has no end_header");
  size_t body_start = bytes.find('\n', end_header);
  if (body_start == absl::string_view::npos) return header_error(1, "PLY header has no end_header line");
  ++body_start;

  std::vector<Element> elements;
  std::optional<bool> binary;
  int line_number = 0;
  for (absl::string_view line : absl::StrSplit(bytes.substr(0, end_header), '\n')) {
    ++line_number;
    const std::vector<absl::string_view> t =
        absl::StrSplit(line, absl::ByAnyChar(" \t\r"), absl::SkipEmpty());
    if (t.empty() || t[0] == "ply" || t[0] == "comment" || t[0] == "obj_info") continue;
    if (t[0] == "format") {
      if (t.size() < 2) return header_error(line_number, "format line needs a format");
      if (t[1] == "ascii") binary = false;
      else if (t[1] == "binary_little_endian") binary = true;
      else if (t[1] == "binary_big_endian") return header_error(line_number, "binary_big_endian PLY is not supported (convert to little-endian or ASCII)");
      else return header_error(line_number, absl::StrCat("unknown PLY format '", t[1], "'"));
    } else if (t[0] == "element") {
      int64_t count;
      if (t.size() != 3 || !internal::ParseInt64(t[2], &count) || count < 0) {
        return header_error(line_number, "element line must be 'element NAME COUNT'");
      }
      elements.push_back({std::string(t[1]), count, {}});
    } else if (t[0] == "property") {
      if (elements.empty()) return header_error(line_number, "property before any element");
      Property p;
      if (t.size() == 5 && t[1] == "list") {
        auto count_type = TypeFromName(t[2]);
        auto item_type = TypeFromName(t[3]);
        if (!count_type || !item_type) return header_error(line_number, "unknown list property type");
        p = {std::string(t[4]), *item_type, count_type};
      } else if (t.size() == 3) {
        auto type = TypeFromName(t[1]);
        if (!type) return header_error(line_number, absl::StrCat("unknown property type '", t[1], "'"));
        p = {std::string(t[2]), *type, std::nullopt};
      } else {
        return header_error(line_number, "malformed property line");
      }
      elements.back().properties.push_back(p);
    } else {
      return header_error(line_number, absl::StrCat("unknown header keyword '", t[0], "'"));
    }
  }
  if (!binary.has_value()) return header_error(1, "PLY header has no format line");

  BodyReader reader(bytes.substr(body_start), *binary, line_number + 1, source);
  std::vector<float> positions;
  std::vector<int32_t> triangles;
  int64_t vertex_count = -1;
  std::vector<int64_t> polygon;
  for (const Element& element : elements) {
    const bool is_vertex = element.name == "vertex";
    const bool is_face = element.name == "face";
    int xyz[3] = {-1, -1, -1};
    int index_property = -1;
    for (size_t i = 0; i < element.properties.size(); ++i) {
      const Property& p = element.properties[i];
      if (is_vertex && !p.count_type) {
        if (p.name == "x") xyz[0] = static_cast<int>(i);
        if (p.name == "y") xyz[1] = static_cast<int>(i);
        if (p.name == "z") xyz[2] = static_cast<int>(i);
      }
      if (is_face && p.count_type && (p.name == "vertex_indices" || p.name == "vertex_index")) {
        index_property = static_cast<int>(i);
      }
    }
    if (is_vertex) {
      if (xyz[0] < 0 || xyz[1] < 0 || xyz[2] < 0) {
        return absl::InvalidArgumentError(absl::StrCat(source, ": vertex element lacks x, y or z"));
      }
      vertex_count = element.count;
      // Every vertex takes at least a byte of the body: a header's count cannot make
      // this reserve more than the file could hold.
      positions.reserve(static_cast<size_t>(std::min<int64_t>(element.count, bytes.size())) * 3);
    }
    if (is_face && index_property < 0) {
      return absl::InvalidArgumentError(absl::StrCat(source, ": face element has no vertex_indices list"));
    }
    if (element.properties.empty() && element.count > 0) {
      // Its rows would read nothing, so any count would "parse" (and take as long as it says).
      return absl::InvalidArgumentError(absl::StrCat(source, ": element '", element.name, "' has ",
                                                     element.count, " rows but no properties"));
    }
    for (int64_t row = 0; row < element.count; ++row) {
      const std::string what = absl::StrCat(element.name, " ", row);
      float xyz_values[3] = {0, 0, 0};
      for (size_t i = 0; i < element.properties.size(); ++i) {
        const Property& p = element.properties[i];
        double value;
        if (p.count_type) {
          double count_value;
          absl::Status s = reader.Read(*p.count_type, what, &count_value);
          if (!s.ok()) return s;
          // A float count type can hold any value; more than int32 items cannot be in a file
          // that fits in memory, and would not convert to int64 beyond 2^63.
          if (count_value < 0 || count_value != std::floor(count_value) ||
              count_value > std::numeric_limits<int32_t>::max()) {
            return reader.Error(absl::StrCat(what, ": bad list length"));
          }
          const int64_t count = static_cast<int64_t>(count_value);
          const bool indices = is_face && static_cast<int>(i) == index_property;
          if (indices && count < 3) {
            return reader.Error(absl::StrCat(what, ": face has ", count, " vertices (at least 3 needed)"));
          }
          polygon.clear();
          for (int64_t j = 0; j < count; ++j) {
            s = reader.Read(p.type, what, &value);
            if (!s.ok()) return s;
            if (!indices) continue;
            if (value != std::floor(value)) return reader.Error(absl::StrCat(what, ": non-integer vertex index"));
            // Range-checked as a double first: a float or double index may not fit an integer.
            if (value < 0 || value > std::numeric_limits<int32_t>::max() ||
                (vertex_count >= 0 && value >= static_cast<double>(vertex_count))) {
              return reader.Error(absl::StrCat(what, ": vertex index ", value, " out of range (file has ",
                                               vertex_count < 0 ? 0 : vertex_count, " vertices)"));
            }
            const int64_t index = static_cast<int64_t>(value);
            for (int64_t previous : polygon) {
              if (previous == index) return reader.Error(absl::StrCat(what, ": face repeats vertex ", index));
            }
            polygon.push_back(index);
          }
          if (indices) {
            for (size_t k = 1; k + 1 < polygon.size(); ++k) {
              triangles.push_back(static_cast<int32_t>(polygon[0]));
              triangles.push_back(static_cast<int32_t>(polygon[k]));
              triangles.push_back(static_cast<int32_t>(polygon[k + 1]));
            }
          }
        } else {
          absl::Status s = reader.Read(p.type, what, &value);
          if (!s.ok()) return s;
          for (int c = 0; c < 3; ++c) {
            if (is_vertex && static_cast<int>(i) == xyz[c]) {
              if (!std::isfinite(value)) return reader.Error(absl::StrCat(what, ": coordinate is not finite"));
              xyz_values[c] = static_cast<float>(value);
            }
          }
        }
      }
      if (is_vertex) positions.insert(positions.end(), xyz_values, xyz_values + 3);
      absl::Status s = reader.EndElement(what);
      if (!s.ok()) return s;
    }
  }
  Mesh mesh;
  const int64_t n = static_cast<int64_t>(positions.size() / 3);
  if (n == 0) return absl::InvalidArgumentError(absl::StrCat(source, ": empty mesh (no vertices)"));
  if (triangles.empty()) return absl::InvalidArgumentError(absl::StrCat(source, ": empty mesh (no faces)"));
  mesh.vertices = Eigen::Map<const Vertices>(positions.data(), n, 3);
  mesh.faces = Eigen::Map<const Faces>(triangles.data(), static_cast<Eigen::Index>(triangles.size() / 3), 3);
  // A face element placed before the vertex element escapes the range check above.
  absl::Status valid = ValidateMesh(mesh, source);
  if (!valid.ok()) return valid;
  return mesh;
}

absl::StatusOr<Mesh> ReadPly(const std::string& path) {
  absl::StatusOr<std::string> bytes = ReadFileToString(path);
  if (!bytes.ok()) return bytes.status();
  return ParsePly(*bytes, path);
}

std::string FormatPly(const Mesh& mesh, const PlyWriteOptions& options) {
  const bool colors = options.colors != nullptr;
  std::string out = absl::StrCat(
      "ply\nformat ", options.binary ? "binary_little_endian" : "ascii", " 1.0\n",
      "comment written by smd\n", "element vertex ", mesh.num_vertices(), "\n",
      "property float x\nproperty float y\nproperty float z\n",
      colors ? "property uchar red\nproperty uchar green\nproperty uchar blue\n" : "",
      "element face ", mesh.num_faces(), "\n", "property list uchar int vertex_indices\n",
      "end_header\n");
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    if (options.binary) {
      out.append(reinterpret_cast<const char*>(&mesh.vertices(v, 0)), 3 * sizeof(float));
      if (colors) out.append(reinterpret_cast<const char*>(&(*options.colors)(v, 0)), 3);
    } else {
      absl::StrAppendFormat(&out, "%.9g %.9g %.9g", mesh.vertices(v, 0), mesh.vertices(v, 1),
                            mesh.vertices(v, 2));
      if (colors) {
        absl::StrAppend(&out, " ", (*options.colors)(v, 0), " ", (*options.colors)(v, 1), " ",
                        (*options.colors)(v, 2));
      }
      out += '\n';
    }
  }
  for (int f = 0; f < mesh.num_faces(); ++f) {
    if (options.binary) {
      out += static_cast<char>(3);
      out.append(reinterpret_cast<const char*>(&mesh.faces(f, 0)), 3 * sizeof(int32_t));
    } else {
      absl::StrAppend(&out, "3 ", mesh.faces(f, 0), " ", mesh.faces(f, 1), " ", mesh.faces(f, 2), "\n");
    }
  }
  return out;
}

absl::Status WritePly(const std::string& path, const Mesh& mesh, const PlyWriteOptions& options) {
  return WriteFileAtomically(path, FormatPly(mesh, options));
}

}  // namespace smd
