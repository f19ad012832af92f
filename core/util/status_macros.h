// Early-return helpers for absl::Status / absl::StatusOr, in the style Abseil uses
// internally (and does not export).
//
//   SMD_RETURN_IF_ERROR(WriteHeader(out));
//   SMD_ASSIGN_OR_RETURN(Mesh mesh, ReadMesh(path));
#ifndef SMD_CORE_UTIL_STATUS_MACROS_H_
#define SMD_CORE_UTIL_STATUS_MACROS_H_

#include "absl/status/status.h"
#include "absl/status/statusor.h"

#define SMD_RETURN_IF_ERROR(expr)                  \
  do {                                             \
    const absl::Status smd_status_ = (expr);       \
    if (!smd_status_.ok()) return smd_status_;     \
  } while (0)

#define SMD_STATUS_CONCAT_INNER_(a, b) a##b
#define SMD_STATUS_CONCAT_(a, b) SMD_STATUS_CONCAT_INNER_(a, b)

#define SMD_ASSIGN_OR_RETURN(lhs, rexpr) \
  SMD_ASSIGN_OR_RETURN_IMPL_(SMD_STATUS_CONCAT_(smd_statusor_, __LINE__), lhs, rexpr)

#define SMD_ASSIGN_OR_RETURN_IMPL_(statusor, lhs, rexpr) \
  auto statusor = (rexpr);                               \
  if (!statusor.ok()) return statusor.status();          \
  lhs = std::move(statusor).value()

#endif  // SMD_CORE_UTIL_STATUS_MACROS_H_
