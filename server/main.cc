// smd-server: serves smd.v1.MotionService (proto/smd/v1/smd.proto) with the model resident
// on the device, plus the standard gRPC health and reflection services.
//
//   smd-server --model models/smd-default.smdmodel --address 0.0.0.0:50051
//
// Every flag can also come from the environment as SMD_<FLAG IN CAPITALS> (SMD_MAX_ROWS=32);
// the command line wins. Prometheus metrics are served on --metrics_address at /metrics.
//
// On SIGTERM or SIGINT: health goes NOT_SERVING, new generations get UNAVAILABLE, running
// and queued ones finish (those still running after --grace_seconds are cancelled), exit 0.
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <cstdio>
#include <cstdlib>
#include <algorithm>
#include <filesystem>
#include <future>
#include <memory>
#include <string>

#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/grpcpp.h>
#include <grpcpp/health_check_service_interface.h>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/flags/reflection.h"
#include "absl/flags/usage.h"
#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "core/model/model_bundle.h"
#include "core/model/motion_generator.h"
#include "core/util/device.h"
#include "core/util/malloc_tuning.h"
#include "server/auth.h"
#include "server/logging.h"
#include "server/metrics_endpoint.h"
#include "server/motion_service.h"
#include "server/scheduler.h"
#include "server/server_metrics.h"
#include "spdlog/spdlog.h"

ABSL_FLAG(std::string, model, "models/smd-default.smdmodel", "model bundle (.smdmodel)");
ABSL_FLAG(std::string, address, "127.0.0.1:50051",
          "listen address host:port; port 0 picks a free port (printed on stdout)");
ABSL_FLAG(std::string, device, "cpu", "cpu, cuda or cuda:N");
ABSL_FLAG(int, max_rows, 48, "STAE rows per denoising step (requests x guidance rows)");
ABSL_FLAG(int, max_queue, 64, "requests waiting beyond the running ones; more get RESOURCE_EXHAUSTED");
ABSL_FLAG(double, grace_seconds, 30, "on SIGTERM, how long running generations may take to finish");
ABSL_FLAG(int, max_chunk_bytes, 3 << 20, "payload bytes per streamed MotionChunk");
ABSL_FLAG(std::string, metrics_address, "0.0.0.0:9464",
          "HTTP host:port for Prometheus /metrics; port 0 picks a free port (printed on stdout); "
          "empty: no metrics endpoint");
ABSL_FLAG(std::string, log_level, "info", "trace, debug, info, warn, error or off");
ABSL_FLAG(std::string, log_format, "text", "text, or json (one object per line)");
ABSL_FLAG(std::string, tls_cert, "", "server certificate chain (PEM); with --tls_key enables TLS");
ABSL_FLAG(std::string, tls_key, "", "server private key (PEM)");
ABSL_FLAG(std::string, tls_client_ca, "", "CA (PEM) that client certificates must chain to: mutual TLS");
ABSL_FLAG(std::string, auth_token_file, "",
          "file holding a bearer token that every MotionService call must send as "
          "\"authorization: Bearer <token>\" (health and reflection stay open)");

namespace {

int signal_pipe[2] = {-1, -1};

void OnSignal(int signal) {
  const unsigned char byte = static_cast<unsigned char>(signal);
  [[maybe_unused]] ssize_t n = write(signal_pipe[1], &byte, 1);  // async-signal-safe
}

// Applies SMD_<FLAG> variables for this file's flags; the command line, parsed afterwards,
// overrides them. Taken from the flag registry, so a new flag gets its variable for free.
bool ApplyEnvironment() {
  for (const auto& [name, flag] : absl::GetAllFlags()) {
    if (!absl::EndsWith(flag->Filename(), "server/main.cc")) continue;
    const std::string variable = "SMD_" + absl::AsciiStrToUpper(name);
    const char* value = std::getenv(variable.c_str());
    if (value == nullptr) continue;
    std::string error;
    if (!flag->ParseFrom(value, &error)) {
      std::fprintf(stderr, "smd-server: %s=\"%s\": %s\n", variable.c_str(), value, error.c_str());
      return false;
    }
  }
  return true;
}

// Runs one short generation end to end, so that first-call costs (allocator growth,
// OpenBLAS threads, CUDA kernel loading) are paid before health reports SERVING.
absl::Status WarmUp(smd::ModelBundle& bundle, smd::server::Scheduler& scheduler) {
  // The encoders' first calls are paid here too (the service's ConditionEncoder makes the
  // same calls, batched).
  smd::MotionGenerator generator(&bundle);
  absl::StatusOr<torch::Tensor> shape = generator.ShapeEmbedding(bundle.body.TemplateMesh().vertices);
  if (!shape.ok()) return shape.status();
  absl::StatusOr<torch::Tensor> dynamic = generator.TextEmbedding("a person walks forward");
  if (!dynamic.ok()) return dynamic.status();
  auto job = std::make_shared<smd::server::GenerationJob>();
  job->id = "warm-up";
  job->shape = *shape;
  job->dynamic = *dynamic;
  job->frames = std::min(20, bundle.config.max_frames);
  job->sampler.kind = smd::SamplerKind::kDdim;
  job->sampler.steps = 2;
  std::promise<absl::Status> finished;
  job->on_done = [&finished](absl::StatusOr<torch::Tensor> x0) { finished.set_value(x0.status()); };
  absl::StatusOr<int> position = scheduler.Submit(job);
  if (!position.ok()) return position.status();
  return finished.get_future().get();
}

}  // namespace

int main(int argc, char** argv) {
  smd::TuneMallocForLargeTensors();
  absl::SetProgramUsageMessage("serves shape-conditioned motion generation over gRPC");
  if (!ApplyEnvironment()) return 2;
  absl::ParseCommandLine(argc, argv);
  // Logs on stderr; stdout carries only the "listening" lines that scripts and tests read.
  if (absl::Status logging = smd::server::ConfigureLogging(absl::GetFlag(FLAGS_log_level),
                                                           absl::GetFlag(FLAGS_log_format));
      !logging.ok()) {
    std::fprintf(stderr, "smd-server: %s\n", std::string(logging.message()).c_str());
    return 2;
  }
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
  // Security settings first: a wrong path should not wait for the model to load.
  absl::StatusOr<std::shared_ptr<grpc::ServerCredentials>> credentials =
      smd::server::MakeServerCredentials({.certificate = absl::GetFlag(FLAGS_tls_cert),
                                          .key = absl::GetFlag(FLAGS_tls_key),
                                          .client_ca = absl::GetFlag(FLAGS_tls_client_ca)});
  if (!credentials.ok()) {
    spdlog::error("{}", std::string(credentials.status().message()));
    return 2;
  }
  smd::server::ServiceOptions options;
  if (!absl::GetFlag(FLAGS_auth_token_file).empty()) {
    absl::StatusOr<smd::server::TokenAuth> auth =
        smd::server::TokenAuth::FromFile(absl::GetFlag(FLAGS_auth_token_file));
    if (!auth.ok()) {
      spdlog::error("{}", std::string(auth.status().message()));
      return 2;
    }
    options.auth = *auth;
  }
  const std::string model_path = absl::GetFlag(FLAGS_model);
  absl::StatusOr<smd::ModelBundle> bundle = smd::LoadModelBundle(model_path, *device);
  if (!bundle.ok()) {
    spdlog::error("{}", bundle.status().ToString());
    return 1;
  }
  const std::string model_name = std::filesystem::path(model_path).filename().string();
  smd::server::ServerMetrics metrics({{"version", SMD_VERSION},
                                      {"model", model_name},
                                      {"body_model", bundle->body.body_model_id},
                                      {"k", std::to_string(bundle->config.k)},
                                      {"device", device->str()}});
  smd::server::BundleDenoiser denoiser(&*bundle);
  {
    // On a scheduler of its own, so that the metrics count only real traffic.
    smd::server::Scheduler warm_up_scheduler(&denoiser, {.max_rows = absl::GetFlag(FLAGS_max_rows)});
    if (absl::Status warm = WarmUp(*bundle, warm_up_scheduler); !warm.ok()) {
      spdlog::error("warm-up generation failed: {}", warm.ToString());
      return 1;
    }
  }
  smd::server::Scheduler scheduler(&denoiser, {.max_rows = absl::GetFlag(FLAGS_max_rows),
                                              .max_queue = absl::GetFlag(FLAGS_max_queue),
                                              .metrics = &metrics});
  options.limits.max_chunk_bytes = absl::GetFlag(FLAGS_max_chunk_bytes);
  options.model_name = model_name;
  options.metrics = &metrics;
  smd::server::MotionService service(&*bundle, &scheduler, options);

  // The load gauges are read from the scheduler on each scrape, before the registry.
  smd::server::MetricsEndpoint metrics_endpoint(metrics.registry, [&] {
    const smd::server::SchedulerLoad load = scheduler.Load();
    metrics.active_requests.Set(load.active);
    metrics.queued_requests.Set(load.queued);
    metrics.pending_denoise_steps.Set(static_cast<double>(load.pending_steps));
  });
  const std::string metrics_address = absl::GetFlag(FLAGS_metrics_address);
  if (!metrics_address.empty()) {
    absl::StatusOr<int> metrics_port = metrics_endpoint.Start(metrics_address);
    if (!metrics_port.ok()) {
      spdlog::error("{}", std::string(metrics_port.status().message()));
      return 1;
    }
    std::printf("smd-server metrics on %s port %d\n", metrics_address.c_str(), *metrics_port);
  }

  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  grpc::ServerBuilder builder;
  int port = 0;
  builder.AddListeningPort(absl::GetFlag(FLAGS_address), *credentials, &port);
  builder.RegisterService(&service);
  // A chunk plus headroom; requests carry one body (7k vertices = 83 KB).
  builder.SetMaxSendMessageSize(absl::GetFlag(FLAGS_max_chunk_bytes) + (1 << 20));
  builder.SetMaxReceiveMessageSize(8 << 20);
  std::unique_ptr<grpc::Server> server = builder.BuildAndStart();
  if (server == nullptr || port == 0) {
    spdlog::error("could not listen on {}", absl::GetFlag(FLAGS_address));
    return 1;
  }
  // The whole server ("") is SERVING by default; the API's service is named too, so
  // probes can ask for it (SetServingStatus(false) on drain covers both).
  server->GetHealthCheckService()->SetServingStatus(smd::v1::MotionService::service_full_name(), true);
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
  metrics_endpoint.Stop();
  spdlog::info("stopped");
  return 0;
}
