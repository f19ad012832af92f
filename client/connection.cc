#include "client/connection.h"

#include <chrono>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "core/util/file_util.h"
#include "core/util/status_macros.h"

namespace smd::client {
namespace {

absl::StatusOr<std::string> ReadFlagFile(const std::string& path, const char* flag) {
  absl::StatusOr<std::string> text = ReadFileToString(path);
  if (!text.ok()) {
    return absl::InvalidArgumentError(absl::StrCat(flag, " ", path, ": ", text.status().message()));
  }
  return text;
}

// A list of replicas becomes one target the round-robin policy spreads calls over.
std::string Target(const std::string& server) {
  if (absl::StrContains(server, "://") || !absl::StrContains(server, ",")) return server;
  return absl::StrCat("ipv4:", server);
}

}  // namespace

absl::StatusOr<Connection> Connection::Create(const ConnectionOptions& options) {
  if (options.server.empty()) return absl::InvalidArgumentError("--server is empty");
  if (options.tls_cert.empty() != options.tls_key.empty()) {
    return absl::InvalidArgumentError("--tls-cert and --tls-key go together (mutual TLS)");
  }
  Connection c;
  c.options_ = options;
  if (!options.token_file.empty()) {
    SMD_ASSIGN_OR_RETURN(std::string token, ReadFlagFile(options.token_file, "--token-file"));
    c.token_ = std::string(absl::StripAsciiWhitespace(token));
    if (c.token_.empty()) return absl::InvalidArgumentError(absl::StrCat("--token-file ", options.token_file, " is empty"));
  }
  std::shared_ptr<grpc::ChannelCredentials> credentials = grpc::InsecureChannelCredentials();
  if (options.tls || !options.tls_ca.empty() || !options.tls_cert.empty()) {
    grpc::SslCredentialsOptions ssl;
    if (!options.tls_ca.empty()) {
      SMD_ASSIGN_OR_RETURN(ssl.pem_root_certs, ReadFlagFile(options.tls_ca, "--tls-ca"));
    }
    if (!options.tls_cert.empty()) {
      SMD_ASSIGN_OR_RETURN(ssl.pem_cert_chain, ReadFlagFile(options.tls_cert, "--tls-cert"));
      SMD_ASSIGN_OR_RETURN(ssl.pem_private_key, ReadFlagFile(options.tls_key, "--tls-key"));
    }
    credentials = grpc::SslCredentials(ssl);
  }
  grpc::ChannelArguments args;
  args.SetMaxReceiveMessageSize(-1);  // the server sizes its chunks (ModelInfo.max_message_bytes)
  args.SetServiceConfigJSON(kServiceConfig);
  // A replica that went away is tried again within 5 s (gRPC's default backoff grows to
  // 120 s), so a restarted one rejoins the rotation quickly.
  args.SetInt(GRPC_ARG_MAX_RECONNECT_BACKOFF_MS, 5000);
  // And the first reconnect comes after 0.1 s, not gRPC's 1 s: kServiceConfig's retries of
  // UNAVAILABLE (within about 1.5 s) can then reach a new connection. With the default, one
  // failed connect attempt failed every retry too (seen once in a test on a loaded machine:
  // a live server, a connect that failed with ENOENT, exit 24).
  args.SetInt(GRPC_ARG_INITIAL_RECONNECT_BACKOFF_MS, 100);
  args.SetInt(GRPC_ARG_MIN_RECONNECT_BACKOFF_MS, 100);
  c.channel_ = grpc::CreateCustomChannel(Target(options.server), credentials, args);
  return c;
}

void Connection::Prepare(grpc::ClientContext* context) const {
  if (!token_.empty()) context->AddMetadata("authorization", "Bearer " + token_);
  if (options_.deadline_seconds > 0) {
    context->set_deadline(std::chrono::system_clock::now() +
                          std::chrono::microseconds(static_cast<int64_t>(options_.deadline_seconds * 1e6)));
  }
}

}  // namespace smd::client
