// Who may call smd-server: transport security (TLS, optionally mutual) and an optional
// bearer token. The health and reflection services stay open so that probes and tooling
// work without the token; every smd.v1.MotionService method checks it.
#ifndef SMD_SERVER_AUTH_H_
#define SMD_SERVER_AUTH_H_

#include <memory>
#include <string>

#include <grpcpp/grpcpp.h>

#include "absl/status/statusor.h"

namespace smd::server {

struct TlsFiles {
  std::string certificate, key;  // PEM; both empty: plaintext
  std::string client_ca;         // PEM; set: clients must present a certificate it signed
};

// Plaintext credentials when `files` is empty, else TLS from the PEM files. Errors name
// the file and the problem (missing, unreadable, only one of certificate and key, ...).
absl::StatusOr<std::shared_ptr<grpc::ServerCredentials>> MakeServerCredentials(const TlsFiles& files);

// "authorization: Bearer <token>" on every call, compared in constant time. Immutable after
// construction, so Check may run on every gRPC thread at once.
class TokenAuth {
 public:
  TokenAuth() = default;  // no token: every call is allowed
  // The token is the file's content without surrounding whitespace; an empty file is an error.
  static absl::StatusOr<TokenAuth> FromFile(const std::string& path);

  bool enabled() const { return !token_.empty(); }
  // OK, or UNAUTHENTICATED saying what is wrong with the call's metadata.
  grpc::Status Check(const grpc::ServerContextBase& context) const;

 private:
  std::string token_;
};

}  // namespace smd::server

#endif  // SMD_SERVER_AUTH_H_
