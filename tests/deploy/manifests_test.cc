// The Kubernetes manifests (deploy/k8s): each overlay renders with `kubectl kustomize`
// (offline) and every document passes the Kubernetes API schemas (web/tools/
// validate-k8s.mjs: kubernetes-models and the Prometheus Operator's CRD schemas), and the
// rendered manifests keep the properties the server relies on.
//
// Every check runs with each kubectl there is: Debian's (kubernetes-client 1.20, whose
// kustomize is v2, the oldest a user can have; what scripts/install-deps.sh installs, or
// unpacks into /opt/smd/kubernetes-client when another kubectl owns /usr/bin/kubectl) and
// the one first on PATH when that is another binary (e.g. kubectl 1.32, kustomize v5). With
// CI=true a missing Debian kubectl fails: the manifests must not depend on the machine's.
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <regex>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "core/util/file_util.h"
#include "tests/testing/temp_directory.h"

namespace smd {
namespace {

// Where scripts/install-deps.sh unpacks Debian's kubernetes-client when the package cannot be
// installed (another package owns /usr/bin/kubectl).
constexpr char kUnpackedDebianKubectl[] = "/opt/smd/kubernetes-client/usr/bin/kubectl";

struct CommandResult {
  int status = -1;  // the exit status; -1 when the command did not exit normally
  std::string out, err;
};

// Runs `command` with the shell, capturing its stdout and stderr apart.
CommandResult RunCommand(const std::string& command) {
  static const std::string dir = testing::MakeTempDirectory("smd_deploy");
  static int n = 0;
  const std::string out = absl::StrCat(dir, "/out", n, ".txt"), err = absl::StrCat(dir, "/err", n, ".txt");
  ++n;
  const int status = std::system(absl::StrCat("(", command, ") > ", out, " 2> ", err).c_str());
  CommandResult result;
  result.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.out = ReadFileToString(out).value_or("");
  result.err = ReadFileToString(err).value_or("");
  return result;
}

struct Kubectl {
  std::string name;  // "Debian's" or "PATH's", for messages
  std::string path;
  std::string version;  // from `kubectl version --client`, e.g. "v1.20.2"
};

// Debian's kubectl: the package's /usr/bin/kubectl when kubernetes-client is installed,
// else the unpacked one; "" when neither is there.
std::string DebianKubectl() {
  const CommandResult dpkg = RunCommand("dpkg-query -W -f='${Status}' kubernetes-client");
  if (dpkg.status == 0 && dpkg.out.find("install ok installed") != std::string::npos) return "/usr/bin/kubectl";
  return std::filesystem::exists(kUnpackedDebianKubectl) ? kUnpackedDebianKubectl : "";
}

// The kubectls to render with, Debian's first. Records a test failure under CI=true when
// Debian's or the Node packages are missing; empty when nothing can be rendered or validated.
std::vector<Kubectl> Kubectls() {
  const bool ci = std::getenv("CI") != nullptr && std::string(std::getenv("CI")) == "true";
  const std::string web = std::string(SMD_SOURCE_DIR) + "/web/node_modules/kubernetes-models";
  if (!std::filesystem::exists(web)) {
    if (ci) ADD_FAILURE() << web << " missing (scripts/install-deps.sh)";
    return {};
  }
  std::vector<Kubectl> kubectls;
  std::error_code ec;
  const std::string debian = DebianKubectl();
  if (!debian.empty()) {
    kubectls.push_back({"Debian's", debian, ""});
  } else if (ci) {
    ADD_FAILURE() << "Debian's kubectl (kubernetes-client) is neither installed nor unpacked at "
                  << kUnpackedDebianKubectl << " (scripts/install-deps.sh)";
  }
  const CommandResult which = RunCommand("command -v kubectl");
  const std::string on_path(absl::StripAsciiWhitespace(which.out));
  if (which.status == 0 && !on_path.empty() &&
      (debian.empty() || !std::filesystem::equivalent(on_path, debian, ec))) {
    kubectls.push_back({"PATH's", on_path, ""});
  }
  for (Kubectl& k : kubectls) {
    // "v1.20.2"; kubectl 1.20 prints a Go struct, newer ones a line.
    const CommandResult version = RunCommand(absl::StrCat(k.path, " version --client"));
    std::smatch m;
    k.version = std::regex_search(version.out, m, std::regex("v\\d+\\.\\d+\\.\\d+")) ? m.str() : "version unknown";
  }
  return kubectls;
}

std::string Describe(const Kubectl& k) { return absl::StrCat(k.name, " kubectl ", k.path, " (", k.version, ")"); }

// The rendered overlay; a test failure (with kubectl's message) when it does not render.
std::string Render(const Kubectl& kubectl, const std::string& overlay) {
  const CommandResult r =
      RunCommand(absl::StrCat(kubectl.path, " kustomize ", SMD_SOURCE_DIR, "/deploy/k8s/overlays/", overlay));
  EXPECT_EQ(r.status, 0) << Describe(kubectl) << " does not render " << overlay << ":\n" << r.err;
  return r.out;
}

class Overlay : public ::testing::TestWithParam<const char*> {};

TEST_P(Overlay, RendersAndPassesTheKubernetesSchemas) {
  const std::vector<Kubectl> kubectls = Kubectls();
  if (kubectls.empty()) GTEST_SKIP() << "kubectl or web/node_modules missing (scripts/install-deps.sh)";
  for (const Kubectl& kubectl : kubectls) {
    SCOPED_TRACE(Describe(kubectl));
    std::printf("%s\n", Describe(kubectl).c_str());
    const CommandResult r = RunCommand(absl::StrCat(kubectl.path, " kustomize ", SMD_SOURCE_DIR, "/deploy/k8s/overlays/",
                                                    GetParam(), " | node ", SMD_SOURCE_DIR,
                                                    "/web/tools/validate-k8s.mjs -"));
    std::printf("%s", r.out.c_str());
    EXPECT_EQ(r.status, 0) << r.out << r.err;
    for (const char* kind : {"Deployment", "Service smd-server:", "Service smd-server-headless",
                             "HorizontalPodAutoscaler", "PodDisruptionBudget", "ConfigMap smd-server-config",
                             "ServiceMonitor", "NetworkPolicy", "ConfigMap smd-prometheus-adapter-rules"}) {
      EXPECT_NE(r.out.find(kind), std::string::npos) << kind << " missing from the render";
    }
  }
}

// Two kustomize versions format the render differently (list indentation, key order); the
// manifests, compared as data, must be the same.
TEST_P(Overlay, EveryKubectlRendersTheSameManifests) {
  const std::vector<Kubectl> kubectls = Kubectls();
  if (kubectls.size() < 2) GTEST_SKIP() << "only " << kubectls.size() << " kubectl here, nothing to compare";
  std::vector<std::string> canonical;
  for (const Kubectl& kubectl : kubectls) {
    const CommandResult r = RunCommand(absl::StrCat(kubectl.path, " kustomize ", SMD_SOURCE_DIR, "/deploy/k8s/overlays/",
                                                    GetParam(), " | node ", SMD_SOURCE_DIR,
                                                    "/tests/deploy/canonical_manifests.mjs"));
    ASSERT_EQ(r.status, 0) << Describe(kubectl) << ": " << r.err;
    canonical.push_back(r.out);
  }
  for (size_t i = 1; i < kubectls.size(); ++i) {
    EXPECT_EQ(canonical[i], canonical[0]) << Describe(kubectls[i]) << " and " << Describe(kubectls[0])
                                          << " render " << GetParam() << " differently";
  }
}

INSTANTIATE_TEST_SUITE_P(Deploy, Overlay, ::testing::Values("cpu", "gpu"));

TEST(Manifests, ProbesGraceAndScalingMatchTheServer) {
  const std::vector<Kubectl> kubectls = Kubectls();
  if (kubectls.empty()) GTEST_SKIP() << "kubectl or web/node_modules missing (scripts/install-deps.sh)";
  const std::string metrics = ReadFileToString(std::string(SMD_SOURCE_DIR) + "/server/server_metrics.cc").value_or("");
  for (const Kubectl& kubectl : kubectls) {
    SCOPED_TRACE(Describe(kubectl));
    const std::string cpu = Render(kubectl, "cpu"), gpu = Render(kubectl, "gpu");
    // gRPC health probes on the server's port.
    for (const char* probe : {"startupProbe:", "readinessProbe:", "livenessProbe:"}) {
      const size_t at = cpu.find(probe);
      ASSERT_NE(at, std::string::npos) << probe;
      // Indentation-insensitive: kubectl's bundled kustomize versions format lists differently.
      EXPECT_TRUE(std::regex_search(cpu.substr(at, 200), std::regex("grpc:\\s*\\n\\s*port: 50051")))
          << cpu.substr(at, 200);
    }
    // The grace period covers the preStop pause plus the server's drain.
    std::smatch grace, drain;
    ASSERT_TRUE(std::regex_search(cpu, grace, std::regex("terminationGracePeriodSeconds: (\\d+)")));
    ASSERT_TRUE(std::regex_search(cpu, drain, std::regex("SMD_GRACE_SECONDS: \"(\\d+)\"")));
    EXPECT_GE(std::stoi(grace[1]), std::stoi(drain[1]) + 5);
    // The HPA's metric is one the server exports.
    EXPECT_NE(cpu.find("name: smd_pending_denoise_steps"), std::string::npos);
    EXPECT_NE(metrics.find("smd_pending_denoise_steps"), std::string::npos);
    // Only the GPU overlay asks for a GPU and runs the model on it.
    EXPECT_EQ(cpu.find("nvidia.com/gpu: 1"), std::string::npos);
    EXPECT_NE(gpu.find("nvidia.com/gpu: 1"), std::string::npos);
    EXPECT_NE(gpu.find("value: cuda"), std::string::npos);
  }
}

}  // namespace
}  // namespace smd
