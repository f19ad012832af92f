#include "client/call_status.h"

#include "absl/strings/cord.h"
#include "absl/strings/str_cat.h"

namespace smd::client {
namespace {

constexpr char kOrigin[] = "smd-client/origin";

const char* Explanation(grpc::StatusCode code) {
  switch (code) {
    case grpc::StatusCode::UNAVAILABLE:
      return "no server answered (is smd-server running there? wrong address or port? TLS on one side only?)";
    case grpc::StatusCode::DEADLINE_EXCEEDED:
      return "the deadline passed before the server finished (raise --deadline, or ask for fewer frames or steps)";
    case grpc::StatusCode::UNAUTHENTICATED:
      return "the server wants a valid bearer token (--token-file)";
    case grpc::StatusCode::PERMISSION_DENIED:
      return "the server refused this client";
    case grpc::StatusCode::INVALID_ARGUMENT:
      return "the server refused the request";
    case grpc::StatusCode::RESOURCE_EXHAUSTED:
      return "the server is overloaded (queue full) or cannot meet the deadline; retry later";
    case grpc::StatusCode::CANCELLED:
      return "the call was cancelled";
    case grpc::StatusCode::UNIMPLEMENTED:
      return "the server does not offer this call (an older smd-server?)";
    default:
      return "the call failed";
  }
}

}  // namespace

std::string CodeName(int code) {
  static const char* kNames[] = {"OK", "CANCELLED", "UNKNOWN", "INVALID_ARGUMENT", "DEADLINE_EXCEEDED",
                                 "NOT_FOUND", "ALREADY_EXISTS", "PERMISSION_DENIED", "RESOURCE_EXHAUSTED",
                                 "FAILED_PRECONDITION", "ABORTED", "OUT_OF_RANGE", "UNIMPLEMENTED",
                                 "INTERNAL", "UNAVAILABLE", "DATA_LOSS", "UNAUTHENTICATED"};
  return code >= 0 && code <= 16 ? kNames[code] : absl::StrCat("CODE_", code);
}

absl::Status FromCall(const grpc::Status& status, absl::string_view what, absl::string_view server) {
  if (status.ok()) return absl::OkStatus();
  absl::Status s(static_cast<absl::StatusCode>(status.error_code()),
                 absl::StrCat(what, " at ", server, ": ", CodeName(status.error_code()), ": ",
                              Explanation(status.error_code()),
                              status.error_message().empty() ? "" : absl::StrCat(": ", status.error_message())));
  s.SetPayload(kOrigin, absl::Cord("server"));
  return s;
}

int ExitCode(const absl::Status& status) {
  if (status.ok()) return 0;
  if (status.GetPayload(kOrigin).has_value()) return kExitServerBase + static_cast<int>(status.code());
  return kExitLocalError;
}

}  // namespace smd::client
