// What a failed call means to a person at a terminal, and smd-client's exit status for it.
//
// Exit status: 0 success; 1 a local problem (a file that cannot be read or written, bad
// input found before calling); 2 bad command-line usage (CLI11 may also use 105-110 for
// usage errors); 10 + the gRPC status code for an error the server (or the transport)
// returned, so scripts can tell them apart:
//
//   13 INVALID_ARGUMENT  the request was refused, the message names the field
//   14 DEADLINE_EXCEEDED --deadline passed before the motion was complete
//   18 RESOURCE_EXHAUSTED the server's queue is full or the deadline cannot be met
//   24 UNAVAILABLE       no server at --server (not running, wrong address, TLS mismatch)
//   26 UNAUTHENTICATED   missing or wrong token (--token-file)
//   and likewise 11 CANCELLED, 12 UNKNOWN, 15 NOT_FOUND, ..., 23 INTERNAL.
#ifndef SMD_CLIENT_CALL_STATUS_H_
#define SMD_CLIENT_CALL_STATUS_H_

#include <string>

#include <grpcpp/grpcpp.h>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"

namespace smd::client {

inline constexpr int kExitLocalError = 1;
inline constexpr int kExitServerBase = 10;

// An absl::Status carrying the gRPC status of the call `what`, with an explanation of
// the code for people; marked as coming from the server (ExitCode gives 10 + code).
absl::Status FromCall(const grpc::Status& status, absl::string_view what, absl::string_view server);

// 0 for OK, 10 + code for FromCall statuses, kExitLocalError for anything else.
int ExitCode(const absl::Status& status);

// The gRPC name of a status code ("UNAVAILABLE").
std::string CodeName(int code);

}  // namespace smd::client

#endif  // SMD_CLIENT_CALL_STATUS_H_
