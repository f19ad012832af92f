// smd-server: serves smd.v1.MotionService (proto/smd/v1/smd.proto) with the model resident
// on the device, plus the standard gRPC health and reflection services.
//
//   smd-server --model models/smd-default.smdmodel --address 0.0.0.0:50051
//
// On SIGTERM or SIGINT: health goes NOT_SERVING, new generations get UNAVAILABLE, running
// and queued ones finish (those still running after --grace_seconds are cancelled), exit 0.
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/grpcpp.h>
#include <grpcpp/health_check_service_interface.h>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/flags/usage.h"
#include "core/model/model_bundle.h"
#include "core/util/device.h"
#include "server/motion_service.h"
#include "server/scheduler.h"
#include "spdlog/sinks/stdout_color_sinks.h"
#include "spdlog/spdlog.h"

ABSL_FLAG(std::string, model, "models/smd-default.smdmodel", "model bundle (.smdmodel)");
ABSL_FLAG(std::string, address, "127.0.0.1:50051",
          "listen address host:port; port 0 picks a free port (printed on stdout)");
ABSL_FLAG(std::string, device, "cpu", "cpu, cuda or cuda:N");
ABSL_FLAG(int, max_rows, 48, "STAE rows per denoising step (requests x guidance rows)");
ABSL_FLAG(int, max_queue, 64, "requests waiting beyond the running ones; more get RESOURCE_EXHAUSTED");
ABSL_FLAG(int, default_steps, 50, "denoising steps when a request gives none");
ABSL_FLAG(double, grace_seconds, 30, "on SIGTERM, how long running generations may take to finish");
ABSL_FLAG(int, max_chunk_bytes, 3 << 20, "payload bytes per streamed MotionChunk");

namespace {

int signal_pipe[2] = {-1, -1};

void OnSignal(int signal) {
  const unsigned char byte = static_cast<unsigned char>(signal);
  [[maybe_unused]] ssize_t n = write(signal_pipe[1], &byte, 1);  // async-signal-safe
}

}  // namespace

int main(int argc, char** argv) {
  absl::SetProgramUsageMessage("serves shape-conditioned motion generation over gRPC");
  absl::ParseCommandLine(argc, argv);
  // Logs on stderr; stdout carries only the "listening" line that scripts and tests read.
  spdlog::set_default_logger(spdlog::stderr_color_mt("smd-server"));
  // SIGTERM/SIGINT only write a byte to a pipe; main waits on it. (A handler, not a
  // blocked mask with sigwait: libraries start threads before main, e.g. OpenBLAS, and a
  // signal delivered to one of those would take the default action and kill the process.)
  if (pipe(signal_pipe) != 0) {
    spdlog::error("pipe: {}", std::strerror(errno));
    return 1;
  }
  struct sigaction action = {};
  action.sa_handler = OnSignal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGTERM, &action, nullptr);
  sigaction(SIGINT, &action, nullptr);

  absl::StatusOr<c10::Device> device = smd::ParseDevice(absl::GetFlag(FLAGS_device));
  if (!device.ok()) {
    spdlog::error("--device: {}", std::string(device.status().message()));
    return 2;
  }
  const std::string model_path = absl::GetFlag(FLAGS_model);
  absl::StatusOr<smd::ModelBundle> bundle = smd::LoadModelBundle(model_path, *device);
  if (!bundle.ok()) {
    spdlog::error("{}", bundle.status().ToString());
    return 1;
  }
  smd::server::Scheduler scheduler(&*bundle, {.max_rows = absl::GetFlag(FLAGS_max_rows),
                                              .max_queue = absl::GetFlag(FLAGS_max_queue)});
  smd::server::ServerLimits limits;
  limits.default_steps = absl::GetFlag(FLAGS_default_steps);
  limits.max_chunk_bytes = absl::GetFlag(FLAGS_max_chunk_bytes);
  smd::server::MotionService service(&*bundle, &scheduler, limits,
                                     std::filesystem::path(model_path).filename().string());

  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  grpc::ServerBuilder builder;
  int port = 0;
  builder.AddListeningPort(absl::GetFlag(FLAGS_address), grpc::InsecureServerCredentials(), &port);
  builder.RegisterService(&service);
  // A chunk plus headroom; requests carry one body (7k vertices = 83 KB).
  builder.SetMaxSendMessageSize(absl::GetFlag(FLAGS_max_chunk_bytes) + (1 << 20));
  builder.SetMaxReceiveMessageSize(8 << 20);
  std::unique_ptr<grpc::Server> server = builder.BuildAndStart();
  if (server == nullptr || port == 0) {
    spdlog::error("could not listen on {}", absl::GetFlag(FLAGS_address));
    return 1;
  }
  const std::string address = absl::GetFlag(FLAGS_address);
  std::printf("smd-server listening on %s port %d\n", address.c_str(), port);
  std::fflush(stdout);
  spdlog::info("model {} (k = {}, {} actions) on {}", model_path, bundle->config.k,
               bundle->action_names.size(), device->str());

  unsigned char signal = 0;
  while (read(signal_pipe[0], &signal, 1) != 1 && errno == EINTR) {
  }
  spdlog::info("signal {}: draining (grace {} s)", static_cast<int>(signal),
               absl::GetFlag(FLAGS_grace_seconds));
  server->GetHealthCheckService()->SetServingStatus(false);
  service.StopAccepting();
  server->Shutdown(std::chrono::system_clock::now() +
                   std::chrono::milliseconds(static_cast<int64_t>(1000 * absl::GetFlag(FLAGS_grace_seconds))));
  scheduler.Shutdown();
  spdlog::info("stopped");
  return 0;
}
