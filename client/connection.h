// How smd-client reaches a server: the target (one address, a comma-separated list of
// replicas, or any gRPC name such as dns:///smd.example:50051), transport security, and
// the bearer token and deadline attached to every call.
//
//   SMD_ASSIGN_OR_RETURN(Connection c, Connection::Create(options));
//   grpc::ClientContext context;
//   c.Prepare(&context);
//   auto stub = smd::v1::MotionService::NewStub(c.channel());
#ifndef SMD_CLIENT_CONNECTION_H_
#define SMD_CLIENT_CONNECTION_H_

#include <memory>
#include <string>

#include <grpcpp/grpcpp.h>

#include "absl/status/statusor.h"

namespace smd::client {

struct ConnectionOptions {
  // host:port; "a:p1,b:p2" for several replicas (IP addresses), balanced round-robin per
  // call; or a gRPC target name ("dns:///name:port" resolves every replica of a name).
  std::string server = "127.0.0.1:50051";
  bool tls = false;          // TLS with the system's trusted roots
  std::string tls_ca;        // PEM: TLS, trusting this CA (implies tls)
  std::string tls_cert;      // PEM: client certificate for mutual TLS (with tls_key)
  std::string tls_key;
  std::string token_file;    // the bearer token, read once (surrounding whitespace dropped)
  double deadline_seconds = 0;  // per call; 0: none
  // How often a GenerateMotion that failed UNAVAILABLE is sent again (kRetryPolicy).
  int retries = 3;
};

// The retry policy, documented for operators (docs/CLIENT.md, docs/DEPLOY.md):
//  - gRPC itself retries any call that fails UNAVAILABLE before the server answered
//    (no replica reachable, a connection refused or reset): up to 5 attempts, backoff
//    0.1 s doubling to 1 s, on whichever replica round-robin picks next (service config);
//    a failed connection is tried again after 0.1 s (growing to 5 s), so the attempts can
//    reach it.
//  - A GenerateMotion that fails UNAVAILABLE after the server accepted it (the replica
//    died mid-call) is sent again whole by RunGenerateMotion, `retries` more times, with
//    the same seed (the client draws one when the request has none), so the motion is
//    the one the first attempt would have returned. Generating has no side effects, so
//    repeating a call is safe. Other codes are never retried.
inline constexpr char kServiceConfig[] = R"({
  "loadBalancingConfig": [{"round_robin": {}}],
  "methodConfig": [{
    "name": [{"service": "smd.v1.MotionService"}, {"service": "grpc.health.v1.Health"}],
    "retryPolicy": {"maxAttempts": 5, "initialBackoff": "0.1s", "maxBackoff": "1s",
                    "backoffMultiplier": 2, "retryableStatusCodes": ["UNAVAILABLE"]}
  }]
})";

class Connection {
 public:
  // INVALID_ARGUMENT naming the flag for an empty server, a certificate without its key
  // (or the reverse), or an unreadable PEM or token file.
  static absl::StatusOr<Connection> Create(const ConnectionOptions& options);

  const std::shared_ptr<grpc::Channel>& channel() const { return channel_; }
  const ConnectionOptions& options() const { return options_; }
  // Adds the token and the deadline to a call's context.
  void Prepare(grpc::ClientContext* context) const;

 private:
  ConnectionOptions options_;
  std::string token_;
  std::shared_ptr<grpc::Channel> channel_;
};

}  // namespace smd::client

#endif  // SMD_CLIENT_CONNECTION_H_
