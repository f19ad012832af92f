// smd-server as operators run it: metrics (read directly and by a real Prometheus), TLS
// and mutual TLS, bearer tokens, JSON logs and configuration from the environment. Each
// test starts its own server process on loopback with the bundled model.
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>
#include <httplib.h>
#include <nlohmann/json.hpp>

#include "tests/server/metrics_scrape.h"
#include "tests/server/test_certificates.h"
#include "tests/server/motion_call.h"
#include "tests/server/server_process.h"
#include "tests/testing/shared_data.h"

namespace smd {
namespace {

using testing::BundledModel;
using testing::Call;
using testing::Result;
using testing::Certificates;
using testing::MakeCertificates;
using testing::Scrape;
using testing::ServerProcess;

std::string FreshDirectory(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) /
                                    (name + "_" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

void WriteText(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

// The template body of the model the server runs, packed as the API wants it.
std::string TemplateVertices(ServerProcess& server) {
  auto stub = v1::MotionService::NewStub(server.Channel());
  grpc::ClientContext context;
  v1::Body body;
  EXPECT_TRUE(stub->GetBody(&context, {}, &body).ok());
  return body.vertices();
}


TEST(Metrics, ValuesMatchTheTrafficSent) {
  ServerProcess server({"--model", BundledModel()});
  ASSERT_TRUE(server.Start()) << server.error();
  ASSERT_GT(server.metrics_port(), 0);
  auto stub = v1::MotionService::NewStub(server.Channel());
  const std::string body = TemplateVertices(server);

  const std::map<std::string, double> idle = Scrape(server.metrics_port());
  EXPECT_EQ(idle.at("smd_requests_total{code=\"OK\"}"), 0);  // present before any traffic
  EXPECT_EQ(idle.at("smd_denoise_steps_total"), 0);           // the warm-up is not counted

  const std::vector<int> frames = {12, 20, 24};
  for (size_t i = 0; i < frames.size(); ++i) {
    v1::GenerateMotionRequest request = testing::WalkRequest(body, 10 + i, frames[i]);
    request.set_steps(5);
    ASSERT_TRUE(Call(*stub, request).status.ok());
  }
  v1::GenerateMotionRequest bad = testing::WalkRequest(body, 1);
  bad.set_frames(0);
  EXPECT_EQ(Call(*stub, bad).status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  bad = testing::WalkRequest(body, 1);
  bad.set_action("moonwalk");
  EXPECT_EQ(Call(*stub, bad).status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);

  const std::map<std::string, double> m = Scrape(server.metrics_port());
  EXPECT_EQ(m.at("smd_requests_total{code=\"OK\"}"), 3);
  EXPECT_EQ(m.at("smd_requests_total{code=\"INVALID_ARGUMENT\"}"), 2);
  EXPECT_EQ(m.at("smd_request_duration_seconds_count"), 5);
  EXPECT_EQ(m.at("smd_queue_duration_seconds_count"), 3);
  EXPECT_EQ(m.at("smd_time_to_first_chunk_seconds_count"), 3);
  EXPECT_EQ(m.at("smd_generated_frames_total"), 12 + 20 + 24);
  EXPECT_EQ(m.at("smd_denoise_steps_total"), 3 * 5);  // one request at a time: 15 forwards
  EXPECT_EQ(m.at("smd_denoise_step_duration_seconds_count"), 15);
  EXPECT_EQ(m.at("smd_batch_rows_count"), 15);
  // Text with both guidance scales: 3 rows (conditional, no dynamic, no shape) per forward.
  EXPECT_EQ(m.at("smd_batch_rows_sum"), 15 * 3);
  EXPECT_EQ(m.at("smd_batch_rows_bucket{le=\"2\"}"), 0);
  EXPECT_EQ(m.at("smd_batch_rows_bucket{le=\"3\"}"), 15);
  EXPECT_GT(m.at("smd_request_duration_seconds_sum"), 0);
  EXPECT_EQ(m.at("smd_request_duration_seconds_bucket{le=\"+Inf\"}"), 5);
  EXPECT_EQ(m.at("smd_active_requests"), 0);
  EXPECT_EQ(m.at("smd_queued_requests"), 0);
  EXPECT_EQ(m.at("smd_pending_denoise_steps"), 0);
  bool info = false;
  for (const auto& [series, value] : m) {
    if (series.rfind("smd_build_info{", 0) == 0) {
      info = true;
      EXPECT_NE(series.find("model=\"smd-default.smdmodel\""), std::string::npos) << series;
      EXPECT_NE(series.find("k=\"256\""), std::string::npos) << series;
      EXPECT_EQ(value, 1);
    }
  }
  EXPECT_TRUE(info) << "smd_build_info is missing";
}

TEST(Metrics, LoadGaugesShowWorkInFlight) {
  ServerProcess server({"--model", BundledModel(), "--max_rows", "3"});  // one request per step
  ASSERT_TRUE(server.Start()) << server.error();
  auto stub = v1::MotionService::NewStub(server.Channel());
  const std::string body = TemplateVertices(server);
  std::vector<std::unique_ptr<grpc::ClientContext>> contexts;
  std::vector<std::unique_ptr<grpc::ClientReader<v1::GenerateMotionResponse>>> readers;
  for (int i = 0; i < 3; ++i) {
    v1::GenerateMotionRequest request = testing::WalkRequest(body, i, 20);
    request.set_steps(200);
    contexts.push_back(std::make_unique<grpc::ClientContext>());
    readers.push_back(stub->GenerateMotion(contexts.back().get(), request));
  }
  // Wait until all three are in: one running, two queued, up to 600 request-steps left.
  std::map<std::string, double> m;
  for (int tries = 0; tries < 200; ++tries) {
    m = Scrape(server.metrics_port());
    if (m["smd_active_requests"] + m["smd_queued_requests"] == 3) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_EQ(m["smd_active_requests"], 1);
  EXPECT_EQ(m["smd_queued_requests"], 2);
  EXPECT_GT(m["smd_pending_denoise_steps"], 400);
  EXPECT_LE(m["smd_pending_denoise_steps"], 600);
  for (auto& context : contexts) context->TryCancel();
  for (auto& reader : readers) {
    v1::GenerateMotionResponse response;
    while (reader->Read(&response)) {
    }
    EXPECT_EQ(reader->Finish().error_code(), grpc::StatusCode::CANCELLED);
  }
  // Cancelled work leaves the gauges at once (between steps).
  for (int tries = 0; tries < 100 && Scrape(server.metrics_port())["smd_pending_denoise_steps"] > 0; ++tries) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  m = Scrape(server.metrics_port());
  EXPECT_EQ(m["smd_pending_denoise_steps"], 0);
  EXPECT_EQ(m["smd_requests_total{code=\"CANCELLED\"}"], 3);
}

// A TCP port that was free a moment ago (for programs that cannot pick their own).
int FreePort() {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof address);
  socklen_t length = sizeof address;
  getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length);
  close(fd);
  return ntohs(address.sin_port);
}

// Polls Prometheus's query API until `query` returns a sample, up to a minute.
nlohmann::json QueryUntilPresent(int port, const std::string& query) {
  httplib::Client client("127.0.0.1", port);
  for (int tries = 0; tries < 300; ++tries) {
    httplib::Result r = client.Get("/api/v1/query", httplib::Params{{"query", query}}, httplib::Headers{});
    if (r && r->status == 200) {
      nlohmann::json body = nlohmann::json::parse(r->body, nullptr, false);
      if (!body.is_discarded() && body["status"] == "success" && !body["data"]["result"].empty()) {
        return body["data"]["result"];
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  return nlohmann::json::array();
}

TEST(Metrics, ScrapedByARealPrometheus) {
  const std::string prometheus = "/usr/bin/prometheus";
  if (!std::filesystem::exists(prometheus)) {
    if (testing::InCi()) FAIL() << prometheus << " is missing (scripts/install-deps.sh installs it)";
    GTEST_SKIP() << prometheus << " not installed (scripts/install-deps.sh installs it)";
  }
  ServerProcess server({"--model", BundledModel()});
  ASSERT_TRUE(server.Start()) << server.error();
  auto stub = v1::MotionService::NewStub(server.Channel());
  const std::string body = TemplateVertices(server);
  for (int i = 0; i < 2; ++i) {
    v1::GenerateMotionRequest request = testing::WalkRequest(body, i, 12);
    request.set_steps(4);
    ASSERT_TRUE(Call(*stub, request).status.ok());
  }

  const std::string dir = FreshDirectory("prometheus");
  WriteText(dir + "/prometheus.yml",
            "global:\n  scrape_interval: 1s\n"
            "scrape_configs:\n  - job_name: smd\n    static_configs:\n      - targets: ['127.0.0.1:" +
                std::to_string(server.metrics_port()) + "']\n");
  const int web_port = FreePort();
  const pid_t pid = testing::Spawn(
      {prometheus, "--config.file=" + dir + "/prometheus.yml", "--storage.tsdb.path=" + dir + "/data",
       "--web.listen-address=127.0.0.1:" + std::to_string(web_port)},
      {}, -1, dir + "/prometheus.log");
  ASSERT_GT(pid, 0);

  const nlohmann::json up = QueryUntilPresent(web_port, "up{job=\"smd\"}");
  const nlohmann::json ok = QueryUntilPresent(web_port, "smd_requests_total{code=\"OK\"}");
  const nlohmann::json frames = QueryUntilPresent(web_port, "smd_generated_frames_total");
  const nlohmann::json p50 = QueryUntilPresent(
      web_port, "histogram_quantile(0.5, smd_request_duration_seconds_bucket)");
  kill(pid, SIGTERM);
  waitpid(pid, nullptr, 0);
  ASSERT_FALSE(up.empty()) << "Prometheus never scraped; its log:\n" << ReadText(dir + "/prometheus.log");
  EXPECT_EQ(up[0]["value"][1], "1");  // the scrape succeeded and parsed
  ASSERT_FALSE(ok.empty());
  EXPECT_EQ(ok[0]["value"][1], "2");
  ASSERT_FALSE(frames.empty());
  EXPECT_EQ(frames[0]["value"][1], "24");
  ASSERT_FALSE(p50.empty());
  EXPECT_GT(std::stod(p50[0]["value"][1].get<std::string>()), 0);
}


grpc::Status ModelInfo(const std::shared_ptr<grpc::Channel>& channel, const std::string& token = "") {
  auto stub = v1::MotionService::NewStub(channel);
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
  if (!token.empty()) context.AddMetadata("authorization", "Bearer " + token);
  v1::ModelInfo info;
  return stub->GetModelInfo(&context, {}, &info);
}

std::shared_ptr<grpc::Channel> TlsChannel(const ServerProcess& server, const Certificates& c,
                                          bool client_certificate) {
  grpc::SslCredentialsOptions options;
  options.pem_root_certs = c.ca();
  if (client_certificate) {
    options.pem_private_key = ReadText(c.dir + "/client.key");
    options.pem_cert_chain = ReadText(c.dir + "/client.pem");
  }
  return server.Channel(grpc::SslCredentials(options));
}

TEST(Tls, ServesTlsAndRefusesPlaintext) {
  const Certificates c = MakeCertificates();
  ASSERT_TRUE(c.ok) << ReadText(c.dir + "/openssl.log");
  ServerProcess server({"--model", BundledModel(), "--tls_cert", c.dir + "/server.pem", "--tls_key",
                        c.dir + "/server.key"});
  ASSERT_TRUE(server.Start()) << server.error();
  const grpc::Status tls = ModelInfo(TlsChannel(server, c, false));
  EXPECT_TRUE(tls.ok()) << tls.error_message();
  EXPECT_FALSE(ModelInfo(server.Channel()).ok());  // a plaintext client gets nothing
  EXPECT_EQ(testing::HealthOf(TlsChannel(server, c, false)), grpc::health::v1::HealthCheckResponse::SERVING);
}

TEST(Tls, MutualTlsRequiresAClientCertificate) {
  const Certificates c = MakeCertificates();
  ASSERT_TRUE(c.ok) << ReadText(c.dir + "/openssl.log");
  ServerProcess server({"--model", BundledModel(), "--tls_cert", c.dir + "/server.pem", "--tls_key",
                        c.dir + "/server.key", "--tls_client_ca", c.dir + "/ca.pem"});
  ASSERT_TRUE(server.Start()) << server.error();
  EXPECT_FALSE(ModelInfo(TlsChannel(server, c, false)).ok());
  const grpc::Status mutual = ModelInfo(TlsChannel(server, c, true));
  EXPECT_TRUE(mutual.ok()) << mutual.error_message();
}

TEST(Tls, BadCertificateFilesAreNamedAtStartup) {
  const std::string dir = FreshDirectory("tls_bad");
  WriteText(dir + "/not.pem", "hello\n");
  ServerProcess missing({"--model", BundledModel(), "--tls_cert", dir + "/absent.pem", "--tls_key", dir + "/not.pem"},
                        {}, dir + "/missing.log");
  EXPECT_FALSE(missing.Start());
  EXPECT_NE(ReadText(dir + "/missing.log").find("--tls_cert: cannot read " + dir + "/absent.pem"), std::string::npos)
      << ReadText(dir + "/missing.log");
  ServerProcess half({"--model", BundledModel(), "--tls_cert", dir + "/not.pem"}, {}, dir + "/half.log");
  EXPECT_FALSE(half.Start());
  EXPECT_NE(ReadText(dir + "/half.log").find("give both or neither"), std::string::npos) << ReadText(dir + "/half.log");
}

TEST(TokenAuth, RejectsCallsWithoutTheToken) {
  const std::string dir = FreshDirectory("token");
  WriteText(dir + "/token", "s3cret-token\n");
  ServerProcess server({"--model", BundledModel(), "--auth_token_file", dir + "/token"});
  ASSERT_TRUE(server.Start()) << server.error();
  EXPECT_EQ(ModelInfo(server.Channel()).error_code(), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_EQ(ModelInfo(server.Channel(), "wrong").error_code(), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_EQ(ModelInfo(server.Channel(), "s3cret-token-and-more").error_code(), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_TRUE(ModelInfo(server.Channel(), "s3cret-token").ok());
  // Probes stay open: health needs no token.
  EXPECT_EQ(testing::HealthOf(server.Channel()), grpc::health::v1::HealthCheckResponse::SERVING);

  auto stub = v1::MotionService::NewStub(server.Channel());
  grpc::ClientContext body_context;
  body_context.AddMetadata("authorization", "Bearer s3cret-token");
  v1::Body body;
  ASSERT_TRUE(stub->GetBody(&body_context, {}, &body).ok());
  v1::GenerateMotionRequest request = testing::WalkRequest(body.vertices(), 3, 12);
  request.set_steps(3);
  const Result refused = Call(*stub, request);
  EXPECT_EQ(refused.status.error_code(), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_EQ(refused.responses.size(), 0u);
  const Result served = Call(*stub, request, std::chrono::milliseconds(0), "s3cret-token");
  EXPECT_TRUE(served.status.ok()) << served.status.error_message();
  EXPECT_EQ(served.frames, 12);
  const std::map<std::string, double> m = Scrape(server.metrics_port());
  EXPECT_EQ(m.at("smd_requests_total{code=\"UNAUTHENTICATED\"}"), 1);
}

TEST(Logging, JsonLinesCarryTheRequestId) {
  const std::string dir = FreshDirectory("json_log");
  ServerProcess server({"--model", BundledModel(), "--log_format", "json", "--log_level", "info"}, {},
                       dir + "/server.log");
  ASSERT_TRUE(server.Start()) << server.error();
  auto stub = v1::MotionService::NewStub(server.Channel());
  v1::GenerateMotionRequest request = testing::WalkRequest(TemplateVertices(server), 4, 12);
  request.set_steps(3);
  request.set_request_id("client-\"id\"-7");  // quotes must be escaped in the JSON
  ASSERT_TRUE(Call(*stub, request).status.ok());
  EXPECT_EQ(server.Terminate(), 0);

  std::istringstream lines(ReadText(dir + "/server.log"));
  std::string line;
  int lines_of_request = 0, total = 0;
  while (std::getline(lines, line)) {
    ++total;
    const nlohmann::json entry = nlohmann::json::parse(line, nullptr, false);
    ASSERT_FALSE(entry.is_discarded()) << "not JSON: " << line;
    EXPECT_TRUE(entry.contains("time") && entry.contains("level") && entry.contains("msg")) << line;
    if (entry.value("request_id", "") == "client-\"id\"-7") ++lines_of_request;
  }
  EXPECT_GE(total, 4);             // model loaded, accepted, done, draining, stopped
  EXPECT_GE(lines_of_request, 2);  // accepted and done
}

TEST(Configuration, EnvironmentSetsFlagsAndTheCommandLineWins) {
  ServerProcess server({"--model", BundledModel(), "--max_rows", "30"}, {"SMD_MAX_QUEUE=7", "SMD_MAX_ROWS=9"});
  ASSERT_TRUE(server.Start()) << server.error();
  auto stub = v1::MotionService::NewStub(server.Channel());
  grpc::ClientContext context;
  v1::ModelInfo info;
  ASSERT_TRUE(stub->GetModelInfo(&context, {}, &info).ok());
  EXPECT_EQ(info.max_queue(), 7);
  EXPECT_EQ(info.max_batch_rows(), 30);

  const std::string dir = FreshDirectory("bad_env");
  ServerProcess bad({"--model", BundledModel()}, {"SMD_MAX_QUEUE=lots"}, dir + "/server.log");
  EXPECT_FALSE(bad.Start());
  EXPECT_NE(ReadText(dir + "/server.log").find("SMD_MAX_QUEUE"), std::string::npos) << ReadText(dir + "/server.log");
  ServerProcess bad_level({"--model", BundledModel(), "--log_level", "loud"}, {}, dir + "/level.log");
  EXPECT_FALSE(bad_level.Start());
  EXPECT_NE(ReadText(dir + "/level.log").find("--log_level"), std::string::npos);
}

}  // namespace
}  // namespace smd
