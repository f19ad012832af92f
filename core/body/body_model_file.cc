#include "core/body/body_model_file.h"

#include <cstdint>
#include <cstring>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/util/byte_io.h"
#include "core/util/checksum.h"
#include "core/util/file_util.h"
#include "core/util/status_macros.h"

namespace smd {
namespace {

constexpr char kMagic[8] = {'S', 'M', 'D', 'B', 'O', 'D', 'Y', '\0'};

// Upper bounds on the header's sizes. Real bodies are far below them (SMPL-X: 10,475
// vertices, 55 joints, 400 shape components); they keep every product below 2^63 so a
// crafted header cannot overflow the size arithmetic or ask for a huge allocation.
constexpr uint32_t kMaxVertices = 1u << 24;
constexpr uint32_t kMaxFaces = 1u << 26;
constexpr uint32_t kMaxShapeComponents = 1u << 16;
constexpr uint32_t kMaxJoints = 1u << 12;

using SparseRowMajor = Eigen::SparseMatrix<float, Eigen::RowMajor>;

struct Header {
  uint32_t n = 0, m = 0, s = 0, p = 0, j = 0;
  uint64_t nnz = 0;
  uint32_t vertex_mirror_size = 0, joint_mirror_size = 0;
};

absl::Status DataLoss(const std::string& source, absl::string_view message) {
  return absl::DataLossError(absl::StrCat(source, ": ", message));
}

// DATA_LOSS unless `count` values of `size` bytes follow, checked before anything is
// allocated for them so a bad count cannot ask for a huge buffer.
absl::Status NeedValues(const ByteReader& r, absl::string_view field, uint64_t count,
                        size_t size) {
  if (count > r.remaining() / size) {
    return absl::DataLossError(absl::StrCat(r.source(), ": truncated while reading ", field,
                                            " (need ", count, " values of ", size, " bytes, ",
                                            r.remaining(), " bytes left)"));
  }
  return absl::OkStatus();
}

template <typename T>
absl::Status ReadVector(ByteReader& r, absl::string_view field, uint64_t count,
                        std::vector<T>* out) {
  SMD_RETURN_IF_ERROR(NeedValues(r, field, count, sizeof(T)));
  out->resize(static_cast<size_t>(count));
  return r.GetArray(field, out->data(), out->size());
}

// Resizes `m` to rows x cols and fills it from the next rows * cols values, in m's storage
// order.
template <typename Matrix>
absl::Status ReadMatrix(ByteReader& r, absl::string_view field, uint64_t rows, uint64_t cols,
                        Matrix* m) {
  using Scalar = typename Matrix::Scalar;
  SMD_RETURN_IF_ERROR(NeedValues(r, field, rows * cols, sizeof(Scalar)));
  m->resize(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols));
  return r.GetArray(field, m->data(), static_cast<size_t>(rows * cols));
}

absl::StatusOr<Header> ReadHeader(ByteReader& r) {
  Header h;
  SMD_ASSIGN_OR_RETURN(h.n, r.GetU32("vertex count"));
  SMD_ASSIGN_OR_RETURN(h.m, r.GetU32("face count"));
  SMD_ASSIGN_OR_RETURN(h.s, r.GetU32("shape component count"));
  SMD_ASSIGN_OR_RETURN(h.p, r.GetU32("posedirs column count"));
  SMD_ASSIGN_OR_RETURN(h.j, r.GetU32("joint count"));
  SMD_ASSIGN_OR_RETURN(h.nnz, r.GetU64("regressor nonzero count"));
  SMD_ASSIGN_OR_RETURN(h.vertex_mirror_size, r.GetU32("vertex mirror size"));
  SMD_ASSIGN_OR_RETURN(h.joint_mirror_size, r.GetU32("joint mirror size"));
  const std::string& source = r.source();
  if (h.n == 0 || h.n > kMaxVertices || h.m > kMaxFaces || h.s > kMaxShapeComponents ||
      h.j == 0 || h.j > kMaxJoints) {
    return DataLoss(source, absl::StrCat("implausible sizes N = ", h.n, ", M = ", h.m,
                                         ", S = ", h.s, ", J = ", h.j));
  }
  if (h.p != 0 && h.p != 9 * (h.j - 1)) {
    return DataLoss(source, absl::StrCat("posedirs has ", h.p, " columns; expected 0 or 9 * (",
                                         h.j, " - 1)"));
  }
  if (h.nnz > uint64_t{h.n} * h.j || h.nnz > INT32_MAX) {
    return DataLoss(source, absl::StrCat("regressor has ", h.nnz, " nonzeros, more than J * N"));
  }
  if ((h.vertex_mirror_size != 0 && h.vertex_mirror_size != h.n) ||
      (h.joint_mirror_size != 0 && h.joint_mirror_size != h.j)) {
    return DataLoss(source, absl::StrCat("mirror map sizes ", h.vertex_mirror_size, " and ",
                                         h.joint_mirror_size, " do not match N = ", h.n,
                                         " and J = ", h.j));
  }
  return h;
}

// Reads the CSR arrays and checks their structure (offsets monotone from 0 to nnz, column
// indices in range and strictly increasing within a row, which Eigen relies on).
absl::Status ReadRegressor(ByteReader& r, const Header& h, SparseRowMajor* out) {
  std::vector<int32_t> offsets, columns;
  std::vector<float> values;
  SMD_RETURN_IF_ERROR(ReadVector(r, "regressor row offsets", uint64_t{h.j} + 1, &offsets));
  SMD_RETURN_IF_ERROR(ReadVector(r, "regressor column indices", h.nnz, &columns));
  SMD_RETURN_IF_ERROR(ReadVector(r, "regressor values", h.nnz, &values));
  if (offsets[0] != 0 || static_cast<uint64_t>(offsets[h.j]) != h.nnz) {
    return DataLoss(r.source(), "regressor row offsets do not run from 0 to nnz");
  }
  for (uint32_t row = 0; row < h.j; ++row) {
    if (offsets[row + 1] < offsets[row]) {
      return DataLoss(r.source(), absl::StrCat("regressor row offsets decrease at row ", row));
    }
    for (int32_t k = offsets[row]; k < offsets[row + 1]; ++k) {
      if (columns[k] < 0 || static_cast<uint32_t>(columns[k]) >= h.n ||
          (k > offsets[row] && columns[k] <= columns[k - 1])) {
        return DataLoss(r.source(), absl::StrCat("regressor row ", row,
                                                 " has an out-of-range or unsorted column"));
      }
    }
  }
  *out = Eigen::Map<const SparseRowMajor>(static_cast<Eigen::Index>(h.j),
                                          static_cast<Eigen::Index>(h.n),
                                          static_cast<Eigen::Index>(h.nnz), offsets.data(),
                                          columns.data(), values.data());
  return absl::OkStatus();
}

}  // namespace

std::string EncodeBodyModel(const BodyModel& model) {
  SparseRowMajor regressor = model.j_regressor;
  regressor.makeCompressed();
  const int n = model.num_vertices(), j = model.num_joints();
  const int s = model.num_shape_components();

  ByteWriter w;
  w.PutRaw(kMagic, sizeof kMagic);
  w.PutU32(kBodyFormatVersion);
  w.PutU32(static_cast<uint32_t>(n));
  w.PutU32(static_cast<uint32_t>(model.faces.rows()));
  w.PutU32(static_cast<uint32_t>(s));
  w.PutU32(static_cast<uint32_t>(model.posedirs.cols()));
  w.PutU32(static_cast<uint32_t>(j));
  w.PutU64(static_cast<uint64_t>(regressor.nonZeros()));
  w.PutU32(static_cast<uint32_t>(model.vertex_mirror.size()));
  w.PutU32(static_cast<uint32_t>(model.joint_mirror.size()));
  w.PutString(model.id);
  w.PutArray(model.v_template.data(), static_cast<size_t>(model.v_template.size()));
  w.PutArray(model.faces.data(), static_cast<size_t>(model.faces.size()));
  w.PutArray(model.shapedirs.data(), static_cast<size_t>(model.shapedirs.size()));
  // An empty posedirs may still have rows; only its columns count.
  if (model.posedirs.cols() > 0) {
    w.PutArray(model.posedirs.data(), static_cast<size_t>(model.posedirs.size()));
  }
  if (regressor.rows() > 0) {
    w.PutArray(regressor.outerIndexPtr(), static_cast<size_t>(regressor.rows()) + 1);
  } else {
    w.PutI32(0);
  }
  w.PutArray(regressor.innerIndexPtr(), static_cast<size_t>(regressor.nonZeros()));
  w.PutArray(regressor.valuePtr(), static_cast<size_t>(regressor.nonZeros()));
  w.PutArray(model.weights.data(), static_cast<size_t>(model.weights.size()));
  for (int p : model.parents) w.PutI32(p);
  for (const std::string& name : model.joint_names) w.PutString(name);
  for (int v : model.vertex_mirror) w.PutI32(v);
  for (int v : model.joint_mirror) w.PutI32(v);
  for (const ShapeComponent& c : model.shape_components) {
    w.PutString(c.name);
    w.PutString(c.description);
    w.PutF32(c.min_value);
    w.PutF32(c.max_value);
  }
  const uint32_t crc = Crc32(w.bytes().data(), w.size());
  w.PutU32(crc);
  return w.Release();
}

absl::StatusOr<BodyModel> DecodeBodyModel(absl::string_view bytes, const std::string& source) {
  if (bytes.size() < sizeof kMagic || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0) {
    return DataLoss(source, "not an smd body model file (bad magic)");
  }
  if (bytes.size() < sizeof kMagic + 8) return DataLoss(source, "truncated body model file");
  // Checksum first: every later field is then trustworthy (up to a deliberate forgery,
  // which the size checks below still keep from overflowing or over-allocating).
  uint32_t stored_crc;
  std::memcpy(&stored_crc, bytes.data() + bytes.size() - 4, 4);
  const uint32_t crc = Crc32(bytes.data(), bytes.size() - 4);
  if (crc != stored_crc) {
    return absl::DataLossError(absl::StrFormat(
        "%s: checksum mismatch (stored %08x, computed %08x): the file is corrupted or truncated",
        source, stored_crc, crc));
  }
  ByteReader r(bytes.substr(0, bytes.size() - 4), source);
  char magic[8];
  SMD_RETURN_IF_ERROR(r.GetArray("magic", magic, 8));
  SMD_ASSIGN_OR_RETURN(uint32_t version, r.GetU32("version"));
  if (version != kBodyFormatVersion) {
    return DataLoss(source, absl::StrCat("body format version ", version,
                                         " is not supported (this build reads ",
                                         kBodyFormatVersion, ")"));
  }
  SMD_ASSIGN_OR_RETURN(const Header h, ReadHeader(r));

  BodyModel model;
  SMD_ASSIGN_OR_RETURN(model.id, r.GetString("id"));
  const uint64_t n = h.n, j = h.j;
  SMD_RETURN_IF_ERROR(ReadMatrix(r, "v_template", n, 3, &model.v_template));
  SMD_RETURN_IF_ERROR(ReadMatrix(r, "faces", h.m, 3, &model.faces));
  SMD_RETURN_IF_ERROR(ReadMatrix(r, "shapedirs", 3 * n, h.s, &model.shapedirs));
  SMD_RETURN_IF_ERROR(ReadMatrix(r, "posedirs", h.p > 0 ? 3 * n : 0, h.p, &model.posedirs));
  SMD_RETURN_IF_ERROR(ReadRegressor(r, h, &model.j_regressor));
  SMD_RETURN_IF_ERROR(ReadMatrix(r, "weights", n, j, &model.weights));
  std::vector<int32_t> ints;
  SMD_RETURN_IF_ERROR(ReadVector(r, "parents", j, &ints));
  model.parents.assign(ints.begin(), ints.end());
  model.joint_names.resize(h.j);
  for (uint32_t k = 0; k < h.j; ++k) {
    SMD_ASSIGN_OR_RETURN(model.joint_names[k], r.GetString("joint name"));
  }
  SMD_RETURN_IF_ERROR(ReadVector(r, "vertex mirror", h.vertex_mirror_size, &ints));
  model.vertex_mirror.assign(ints.begin(), ints.end());
  SMD_RETURN_IF_ERROR(ReadVector(r, "joint mirror", h.joint_mirror_size, &ints));
  model.joint_mirror.assign(ints.begin(), ints.end());
  model.shape_components.resize(h.s);
  for (ShapeComponent& c : model.shape_components) {
    SMD_ASSIGN_OR_RETURN(c.name, r.GetString("shape component name"));
    SMD_ASSIGN_OR_RETURN(c.description, r.GetString("shape component description"));
    SMD_ASSIGN_OR_RETURN(c.min_value, r.GetF32("shape component min"));
    SMD_ASSIGN_OR_RETURN(c.max_value, r.GetF32("shape component max"));
  }
  if (r.remaining() != 0) {
    return DataLoss(source, absl::StrCat(r.remaining(), " unexpected bytes after the last field"));
  }
  if (absl::Status s = ValidateBodyModel(model); !s.ok()) {
    return absl::InvalidArgumentError(absl::StrCat(source, ": ", s.message()));
  }
  return model;
}

absl::Status SaveBodyModel(const BodyModel& model, const std::string& path) {
  return WriteFileAtomically(path, EncodeBodyModel(model));
}

absl::StatusOr<BodyModel> LoadBodyModel(const std::string& path) {
  SMD_ASSIGN_OR_RETURN(std::string bytes, ReadFileToString(path));
  return DecodeBodyModel(bytes, path);
}

uint64_t BodyModelHash(const BodyModel& model) {
  const std::string bytes = EncodeBodyModel(model);
  uint64_t h = 14695981039346656037ull;  // FNV-1a offset basis
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;  // FNV prime
  }
  return h;
}

}  // namespace smd
