// The Kubernetes manifests (deploy/k8s): each overlay renders with `kubectl kustomize`
// (offline) and every document passes the Kubernetes API schemas (web/tools/
// validate-k8s.mjs: kubernetes-models and the Prometheus Operator's CRD schemas), and the
// rendered manifests keep the properties the server relies on.
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include <gtest/gtest.h>

#include "absl/strings/str_cat.h"
#include "core/util/file_util.h"
#include "tests/testing/temp_directory.h"

namespace smd {
namespace {

bool ToolsPresent() {
  const std::string web = std::string(SMD_SOURCE_DIR) + "/web/node_modules/kubernetes-models";
  const bool ok = std::filesystem::exists(web) && std::system("command -v kubectl > /dev/null 2>&1") == 0;
  if (!ok && std::getenv("CI") != nullptr) ADD_FAILURE() << "kubectl or " << web << " missing";
  return ok;
}

// Runs `command`, returning its exit status and (via *out) its stdout and stderr.
int RunCommand(const std::string& command, std::string* out) {
  static const std::string dir = testing::MakeTempDirectory("smd_deploy");
  static int n = 0;
  const std::string file = absl::StrCat(dir, "/out", n++, ".txt");
  const int status = std::system(absl::StrCat(command, " > ", file, " 2>&1").c_str());
  *out = ReadFileToString(file).value_or("");
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string Render(const std::string& overlay) {
  std::string yaml;
  const int status = RunCommand(absl::StrCat("kubectl kustomize ", SMD_SOURCE_DIR, "/deploy/k8s/overlays/", overlay,
                                      " 2>/dev/null"), &yaml);
  EXPECT_EQ(status, 0) << yaml;
  return yaml;
}

class Overlay : public ::testing::TestWithParam<const char*> {};

TEST_P(Overlay, RendersAndPassesTheKubernetesSchemas) {
  if (!ToolsPresent()) GTEST_SKIP() << "kubectl or web/node_modules missing (scripts/install-deps.sh)";
  std::string report;
  const int status = RunCommand(absl::StrCat("kubectl kustomize ", SMD_SOURCE_DIR, "/deploy/k8s/overlays/", GetParam(),
                                      " 2>/dev/null | node ", SMD_SOURCE_DIR, "/web/tools/validate-k8s.mjs -"),
                         &report);
  std::printf("%s", report.c_str());
  EXPECT_EQ(status, 0) << report;
  for (const char* kind : {"Deployment", "Service smd-server:", "Service smd-server-headless", "HorizontalPodAutoscaler",
                           "PodDisruptionBudget", "ConfigMap smd-server-config", "ServiceMonitor", "NetworkPolicy",
                           "ConfigMap smd-prometheus-adapter-rules"}) {
    EXPECT_NE(report.find(kind), std::string::npos) << kind << " missing from the render";
  }
}

INSTANTIATE_TEST_SUITE_P(Deploy, Overlay, ::testing::Values("cpu", "gpu"));

TEST(Manifests, ProbesGraceAndScalingMatchTheServer) {
  if (!ToolsPresent()) GTEST_SKIP() << "kubectl missing";
  const std::string cpu = Render("cpu"), gpu = Render("gpu");
  // gRPC health probes on the server's port.
  for (const char* probe : {"startupProbe:", "readinessProbe:", "livenessProbe:"}) {
    const size_t at = cpu.find(probe);
    ASSERT_NE(at, std::string::npos) << probe;
    // Indentation-insensitive: kubectl's bundled kustomize versions format lists differently.
    EXPECT_TRUE(std::regex_search(cpu.substr(at, 200), std::regex("grpc:\\s*\\n\\s*port: 50051"))) << cpu.substr(at, 200);
  }
  // The grace period covers the preStop pause plus the server's drain.
  std::smatch grace, drain;
  ASSERT_TRUE(std::regex_search(cpu, grace, std::regex("terminationGracePeriodSeconds: (\\d+)")));
  ASSERT_TRUE(std::regex_search(cpu, drain, std::regex("SMD_GRACE_SECONDS: \"(\\d+)\"")));
  EXPECT_GE(std::stoi(grace[1]), std::stoi(drain[1]) + 5);
  // The HPA's metric is one the server exports.
  const std::string metrics = ReadFileToString(std::string(SMD_SOURCE_DIR) + "/server/server_metrics.cc").value_or("");
  EXPECT_NE(cpu.find("name: smd_pending_denoise_steps"), std::string::npos);
  EXPECT_NE(metrics.find("smd_pending_denoise_steps"), std::string::npos);
  // Only the GPU overlay asks for a GPU and runs the model on it.
  EXPECT_EQ(cpu.find("nvidia.com/gpu: 1"), std::string::npos);
  EXPECT_NE(gpu.find("nvidia.com/gpu: 1"), std::string::npos);
  EXPECT_NE(gpu.find("value: cuda"), std::string::npos);
}

}  // namespace
}  // namespace smd
