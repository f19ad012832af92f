// The body model file (.smdbody): one versioned, checksummed, little-endian format for
// every body source (procedural, SMPL family, MakeHuman), so the rest of smd reads one thing.
//
//   field (in order)                          type
//   magic "SMDBODY\0"                         8 bytes
//   format version (kBodyFormatVersion)       u32
//   N vertices, M faces, S shape components,  u32 x 5
//     P posedirs columns (0 or 9 (J - 1)), J joints
//   nnz of j_regressor                        u64
//   vertex_mirror size (0 or N),              u32 x 2
//     joint_mirror size (0 or J)
//   id                                        string (u32 length + UTF-8)
//   v_template [N, 3] row-major               f32[3N]
//   faces [M, 3] row-major                    i32[3M]
//   shapedirs [3N, S] column after column     f32[3N * S]
//   posedirs [3N, P] column after column      f32[3N * P]
//   j_regressor as CSR: row offsets,          i32[J + 1], i32[nnz], f32[nnz]
//     column indices, values
//   weights [N, J] column after column        f32[N * J]
//   parents                                   i32[J]
//   joint names                               string x J
//   vertex_mirror, joint_mirror               i32[..], i32[..]
//   shape components: name, description,      (string, string, f32, f32) x S
//     min_value, max_value
//   CRC-32 of every byte before it            u32
//
//   SMD_RETURN_IF_ERROR(SaveBodyModel(body, "procedural.smdbody"));
//   SMD_ASSIGN_OR_RETURN(BodyModel b, LoadBodyModel("procedural.smdbody"));
//   uint64_t id = BodyModelHash(b);   // same content -> same hash, on every machine
//
// Encoding is deterministic: the same BodyModel always gives the same bytes.
#ifndef SMD_CORE_BODY_BODY_MODEL_FILE_H_
#define SMD_CORE_BODY_BODY_MODEL_FILE_H_

#include <cstdint>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/body/body_model.h"

namespace smd {

inline constexpr uint32_t kBodyFormatVersion = 1;

// The file bytes of `model`. REQUIRES: the sizes of `model` agree with one another (as
// ValidateBodyModel checks); encoding an inconsistent model gives bytes Decode refuses.
std::string EncodeBodyModel(const BodyModel& model);

// Parses bytes made by EncodeBodyModel. DATA_LOSS naming `source` if they are truncated,
// have trailing bytes, the wrong magic or version, implausible sizes, or fail the
// checksum (checked before any field is parsed); INVALID_ARGUMENT naming `source` if the
// decoded model fails ValidateBodyModel.
absl::StatusOr<BodyModel> DecodeBodyModel(absl::string_view bytes, const std::string& source);

// Writes EncodeBodyModel(model) atomically (parent directories are created). Does not
// validate: callers that build models validate them first.
absl::Status SaveBodyModel(const BodyModel& model, const std::string& path);

// Reads and decodes `path`; NOT_FOUND if it does not exist, otherwise as DecodeBodyModel.
absl::StatusOr<BodyModel> LoadBodyModel(const std::string& path);

// A stable 64-bit hash (FNV-1a) of EncodeBodyModel(model): the body-model id that model
// bundles and datasets record to check they are used with the body they were made for.
uint64_t BodyModelHash(const BodyModel& model);

}  // namespace smd

#endif  // SMD_CORE_BODY_BODY_MODEL_FILE_H_
