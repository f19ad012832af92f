// Horizontal scale on one machine: smd-server replicas on loopback behind smd-client's
// client-side round-robin (a comma-separated --server list). A bench spreads its calls
// over them; a replica killed mid-load loses no call (the client sends an interrupted
// generation again, client/connection.h), the survivors stay SERVING, and a replica
// restarted on the same port rejoins the rotation of the same running client.
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "tests/server/metrics_scrape.h"
#include "tests/server/motion_call.h"
#include "tests/server/server_process.h"
#include "tests/testing/temp_directory.h"

namespace smd {
namespace {

using testing::BundledModel;
using testing::Scrape;
using testing::ServerProcess;

double OkCalls(const ServerProcess& s) { return Scrape(s.metrics_port())["smd_requests_total{code=\"OK\"}"]; }

std::string ReadAll(const std::string& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// Starts smd-client with `args`; its stdout goes to `out_path`.
pid_t StartClient(std::vector<std::string> args, const std::string& out_path, const std::string& err_path) {
  args.insert(args.begin(), SMD_CLIENT_BINARY);
  const int out = ::open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  return testing::Spawn(args, {}, out, err_path);
}

int Wait(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::vector<std::unique_ptr<ServerProcess>> StartReplicas(int n) {
  std::vector<std::unique_ptr<ServerProcess>> replicas;
  for (int i = 0; i < n; ++i) {
    replicas.push_back(std::make_unique<ServerProcess>(std::vector<std::string>{"--model", BundledModel()}));
    EXPECT_TRUE(replicas.back()->Start()) << replicas.back()->error();
  }
  return replicas;
}

std::string Addresses(const std::vector<std::unique_ptr<ServerProcess>>& replicas) {
  std::vector<std::string> a;
  for (const auto& r : replicas) a.push_back(r->address());
  return absl::StrJoin(a, ",");
}

TEST(Replicas, RoundRobinSpreadsABenchOverThem) {
  const auto replicas = StartReplicas(3);
  const std::string dir = testing::MakeTempDirectory("smd_replicas");
  const pid_t bench = StartClient({"bench", "--server", Addresses(replicas), "--concurrency", "3", "--requests",
                                   "18", "--frames", "20", "--steps", "4", "--json", "-"},
                                  dir + "/out.json", dir + "/err.txt");
  ASSERT_EQ(Wait(bench), 0) << ReadAll(dir + "/err.txt");
  const nlohmann::json report = nlohmann::json::parse(ReadAll(dir + "/out.json"));
  EXPECT_EQ(report["ok"], 18);
  double total = 0;
  for (const auto& r : replicas) {
    const double calls = OkCalls(*r);
    std::printf("%s served %.0f calls\n", r->address().c_str(), calls);
    EXPECT_GE(calls, 3) << r->address();  // round-robin, not all on one
    total += calls;
  }
  EXPECT_EQ(total, 18);
}

TEST(Replicas, AKilledReplicaLosesNoCallAndARestartedOneRejoins) {
  auto replicas = StartReplicas(3);
  const std::string dir = testing::MakeTempDirectory("smd_replicas");
  const int killed_port = replicas[1]->port();
  // Open loop, 6 calls/s for 20 s: about two calls a second for each replica, each ~0.3 s
  // of compute, so the one killed has work in flight.
  const pid_t bench = StartClient({"bench", "--server", Addresses(replicas), "--rate", "6", "--requests", "120",
                                   "--frames", "40", "--steps", "10", "--json", "-"},
                                  dir + "/out.json", dir + "/err.txt");
  std::this_thread::sleep_for(std::chrono::milliseconds(2500));
  replicas[1]->Kill();
  for (int i : {0, 2}) EXPECT_EQ(testing::HealthOf(replicas[i]->Channel()),
                                 grpc::health::v1::HealthCheckResponse::SERVING);
  std::this_thread::sleep_for(std::chrono::seconds(1));
  // The same address again, as a restarted pod behind the same name.
  replicas[1] = std::make_unique<ServerProcess>(
      std::vector<std::string>{"--model", BundledModel(), "--address", absl::StrCat("127.0.0.1:", killed_port)});
  ASSERT_TRUE(replicas[1]->Start()) << replicas[1]->error();
  const auto restarted = std::chrono::steady_clock::now();

  ASSERT_EQ(Wait(bench), 0) << ReadAll(dir + "/err.txt");
  const double after_restart = std::chrono::duration<double>(std::chrono::steady_clock::now() - restarted).count();
  const nlohmann::json report = nlohmann::json::parse(ReadAll(dir + "/out.json"));
  std::printf("%s\n", report.dump().c_str());
  EXPECT_EQ(report["requests"], 120);
  EXPECT_EQ(report["ok"], 120) << report.dump();  // no call lost
  EXPECT_TRUE(report["errors"].empty()) << report.dump();
  // The restarted replica took calls from the same client before the load ended.
  const double rejoined = OkCalls(*replicas[1]);
  std::printf("restarted replica served %.0f calls in the %.1f s after it was up; %d calls retried\n", rejoined,
              after_restart, report["retried"].get<int>());
  EXPECT_GE(rejoined, 1);
  for (int i : {0, 2}) EXPECT_EQ(testing::HealthOf(replicas[i]->Channel()),
                                 grpc::health::v1::HealthCheckResponse::SERVING);
}

}  // namespace
}  // namespace smd
