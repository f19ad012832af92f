// `smd-client info` (what the server's model offers) and `smd-client health` (the
// standard gRPC health check; exit 0 only when SERVING, for container health checks).
#include <cstdio>

#include <google/protobuf/util/json_util.h>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "client/call_status.h"
#include "client/commands.h"
#include "core/util/status_macros.h"
#include "grpc/health/v1/health.grpc.pb.h"

namespace smd::client {
namespace {

// Exit status of `health` when the server answers but is not SERVING (draining, warming up).
constexpr int kExitNotServing = 3;

absl::Status Info(const ConnectionOptions& options, bool json) {
  SMD_ASSIGN_OR_RETURN(Connection connection, Connection::Create(options));
  auto stub = v1::MotionService::NewStub(connection.channel());
  grpc::ClientContext context;
  connection.Prepare(&context);
  v1::ModelInfo info;
  SMD_RETURN_IF_ERROR(FromCall(stub->GetModelInfo(&context, {}, &info), "GetModelInfo", options.server));
  if (json) {
    std::string text;
    google::protobuf::util::JsonPrintOptions print;
    print.add_whitespace = true;
    print.preserve_proto_field_names = true;
    (void)google::protobuf::util::MessageToJsonString(info, &text, print);
    std::printf("%s\n", text.c_str());
    return absl::OkStatus();
  }
  std::printf("model        %s (body %s, topology %s)\n", info.model().c_str(), info.body_model_id().c_str(),
              info.topology_hash().c_str());
  std::printf("motion       k = %d coefficients, %.0f fps, at most %d frames\n", info.k(), info.fps(),
              info.max_frames());
  std::printf("body         %d vertices, %d joints, %d shape components\n", info.num_vertices(), info.num_joints(),
              info.num_shape_components());
  for (const v1::ShapeComponent& c : info.shape_components()) {
    std::printf("  %-14s [%.1f, %.1f] %s\n", c.name().c_str(), c.min(), c.max(), c.description().c_str());
  }
  std::printf("actions      %s\n", absl::StrJoin(info.actions(), ", ").c_str());
  std::printf("sampling     %s-%d by default (T = %d), guidance s_d %.2f, s_s %.2f\n",
              info.default_sampler() == v1::SAMPLER_DDPM ? "ddpm" : "ddim", info.default_steps(),
              info.diffusion_steps(), info.default_guidance_dynamic(), info.default_guidance_shape());
  std::printf("limits       text %d bytes, queue %d, %d rows per step, messages %lld bytes\n", info.max_text_bytes(),
              info.max_queue(), info.max_batch_rows(), static_cast<long long>(info.max_message_bytes()));
  return absl::OkStatus();
}

int Health(const ConnectionOptions& options, const std::string& service) {
  absl::StatusOr<Connection> connection = Connection::Create(options);
  if (!connection.ok()) return Report(connection.status());
  auto stub = grpc::health::v1::Health::NewStub(connection->channel());
  grpc::ClientContext context;
  connection->Prepare(&context);
  grpc::health::v1::HealthCheckRequest request;
  request.set_service(service);
  grpc::health::v1::HealthCheckResponse response;
  const absl::Status status = FromCall(stub->Check(&context, request, &response), "Health.Check", options.server);
  if (!status.ok()) return Report(status);
  const std::string name = grpc::health::v1::HealthCheckResponse::ServingStatus_Name(response.status());
  std::printf("%s%s: %s\n", options.server.c_str(), service.empty() ? "" : (" " + service).c_str(), name.c_str());
  return response.status() == grpc::health::v1::HealthCheckResponse::SERVING ? 0 : kExitNotServing;
}

}  // namespace

void AddInfoCommands(CLI::App& app, const ConnectionOptions* connection, int* exit_code) {
  auto json = std::make_shared<bool>(false);
  CLI::App* info = app.add_subcommand("info", "what the server's model offers (actions, body, limits)");
  info->add_flag("--json", *json, "print ModelInfo as JSON");
  info->callback([connection, json, exit_code] { *exit_code = Report(Info(*connection, *json)); });

  auto service = std::make_shared<std::string>();
  CLI::App* health = app.add_subcommand(
      "health", "the gRPC health check: exit 0 when SERVING, 3 when not, 10 + code when the call fails");
  health->add_option("--service", *service, "a service name (smd.v1.MotionService); empty: the whole server");
  health->callback([connection, service, exit_code] { *exit_code = Health(*connection, *service); });
}

}  // namespace smd::client
