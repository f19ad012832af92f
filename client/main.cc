// smd-client: smd-server from a terminal. `smd-client --help` lists the subcommands;
// exit statuses are in client/call_status.h and docs/CLIENT.md.
#include <cstdio>
#include <optional>

#include <CLI/CLI.hpp>

#include "client/call_status.h"
#include "client/commands.h"
#include "smd/v1/smd.grpc.pb.h"

namespace smd::client {

void AddMotionFlags(CLI::App* cmd, MotionRequestArgs* a) {
  cmd->add_option("--mesh", a->mesh, "target body, .obj or .ply in the model's topology, any pose");
  cmd->add_option("--shape", a->shape, "target body as shape parameters: name=value,... or values in order");
  cmd->add_option("--text", a->text, "what the person does, e.g. \"a person walks forward\"");
  cmd->add_option("--action", a->action, "an action class instead of text (smd-client info lists them)");
  cmd->add_option("--frames", a->frames, "length in frames (default: 4 seconds)");
  cmd->add_option("--seconds", a->seconds, "length in seconds");
  cmd->add_option_function<uint64_t>("--seed", [a](uint64_t s) { a->seed = s; },
                                     "same seed, same motion (default: drawn at random and printed)");
  cmd->add_option("--sampler", a->sampler, "ddpm or ddim (default: the model's)")
      ->check(CLI::IsMember({"ddpm", "ddim"}));
  cmd->add_option("--steps", a->steps, "denoising steps (default: the model's)");
  cmd->add_option_function<float>("--guidance-dynamic", [a](float s) { a->guidance_dynamic = s; },
                                  "s_d, how strongly the text or action steers");
  cmd->add_option_function<float>("--guidance-shape", [a](float s) { a->guidance_shape = s; },
                                  "s_s, how strongly the body shape steers");
}

int Report(const absl::Status& status) {
  if (!status.ok()) std::fprintf(stderr, "smd-client: %s\n", std::string(status.message()).c_str());
  return ExitCode(status);
}

absl::Status FetchModel(const Connection& connection, v1::ModelInfo* info, v1::Body* body) {
  auto stub = v1::MotionService::NewStub(connection.channel());
  {
    grpc::ClientContext context;
    connection.Prepare(&context);
    absl::Status s = FromCall(stub->GetModelInfo(&context, {}, info), "GetModelInfo", connection.options().server);
    if (!s.ok()) return s;
  }
  grpc::ClientContext context;
  connection.Prepare(&context);
  return FromCall(stub->GetBody(&context, {}, body), "GetBody", connection.options().server);
}

}  // namespace smd::client

int main(int argc, char** argv) {
  CLI::App app{"smd-client: generate motions with smd-server, check it, and load it"};
  app.require_subcommand(1);
  app.fallthrough();  // the connection flags may also follow the subcommand
  smd::client::ConnectionOptions connection;
  if (const char* server = std::getenv("SMD_SERVER"); server != nullptr && *server != '\0') connection.server = server;
  app.add_option("--server", connection.server,
                 "host:port, a comma-separated list of replicas, or a gRPC target such as dns:///name:port "
                 "(default $SMD_SERVER or 127.0.0.1:50051)");
  app.add_flag("--tls", connection.tls, "TLS, trusting the system's certificate authorities");
  app.add_option("--tls-ca", connection.tls_ca, "TLS, trusting this CA certificate (PEM)");
  app.add_option("--tls-cert", connection.tls_cert, "client certificate for mutual TLS (PEM)");
  app.add_option("--tls-key", connection.tls_key, "its private key (PEM)");
  app.add_option("--token-file", connection.token_file, "file holding the bearer token");
  app.add_option("--deadline", connection.deadline_seconds, "seconds each call may take (default: no limit)");
  app.add_option("--retries", connection.retries,
                 "times a generation is sent again when its replica fails mid-call (UNAVAILABLE)")
      ->capture_default_str();
  int exit_code = 0;
  smd::client::AddGenerateCommand(app, &connection, &exit_code);
  smd::client::AddInfoCommands(app, &connection, &exit_code);
  smd::client::AddBenchCommand(app, &connection, &exit_code);
  CLI11_PARSE(app, argc, argv);
  return exit_code;
}
