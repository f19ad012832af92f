// smd-client as users run it: the real binary against a real smd-server on the bundled
// model. Files it writes are read back with the project's readers; exit statuses and
// messages are checked for each kind of failure; bench's counts are checked against the
// server's own metrics.
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "absl/strings/str_cat.h"
#include "core/export/motion_gltf.h"
#include "core/export/motion_npz.h"
#include "core/motion/bvh.h"
#include "tests/server/metrics_scrape.h"
#include "tests/server/motion_call.h"
#include "tests/server/server_process.h"
#include "tests/server/test_certificates.h"
#include "tests/testing/temp_directory.h"

namespace smd {
namespace {

using testing::BundledModel;
using testing::Scrape;
using testing::ServerProcess;

std::string TempDirectory() {
  static const std::string dir = testing::MakeTempDirectory("smd_client");
  return dir;
}

std::string ReadAll(const std::string& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

struct ClientRun {
  int exit_code = -1;
  std::string out, err;
};

// Runs smd-client with `args` to its end.
ClientRun RunClient(std::vector<std::string> args) {
  static int n = 0;
  const std::string base = absl::StrCat(TempDirectory(), "/run", n++);
  args.insert(args.begin(), SMD_CLIENT_BINARY);
  const int out = ::open((base + ".out").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  const pid_t pid = testing::Spawn(args, {}, out, base + ".err");
  int status = 0;
  waitpid(pid, &status, 0);
  ClientRun r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = ReadAll(base + ".out");
  r.err = ReadAll(base + ".err");
  return r;
}

ServerProcess& Server() {
  static ServerProcess* server = [] {
    auto* s = new ServerProcess({"--model", BundledModel()});
    EXPECT_TRUE(s->Start()) << s->error();
    return s;
  }();
  return *server;
}

std::vector<std::string> Generate(const std::string& out, std::vector<std::string> extra = {}) {
  std::vector<std::string> args = {"generate", "--server", Server().address(), "--text", "a person walks forward",
                                   "--frames", "30", "--steps", "5", "--seed", "7", "--out", out};
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

TEST(SmdClient, GeneratesAGlbThatReadsBackAndValidates) {
  const std::string path = TempDirectory() + "/walk.glb";
  const ClientRun r = RunClient(Generate(path));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("wrote " + path + ": 30 frames at 20 fps, seed 7"), std::string::npos) << r.out;
  // The progress bar, fed by the server's Progress messages (plain lines off a terminal).
  EXPECT_NE(r.err.find("denoising: step 5/5"), std::string::npos) << r.err;
  absl::StatusOr<MeshMotion> glb = ReadMotionGlb(path);
  ASSERT_TRUE(glb.ok()) << glb.status();
  EXPECT_EQ(glb->num_frames(), 30);
  EXPECT_EQ(glb->num_vertices(), 6942);
  const std::string web = std::string(SMD_SOURCE_DIR) + "/web";
  if (std::filesystem::exists(web + "/node_modules/gltf-validator")) {
    EXPECT_EQ(std::system(absl::StrCat("node ", web, "/validate-gltf.mjs ", path, " > /dev/null").c_str()), 0);
  } else if (std::getenv("CI") != nullptr) {
    ADD_FAILURE() << "gltf-validator is not installed in " << web;
  }
}

TEST(SmdClient, SameSeedSameMotionAndEveryFormat) {
  const std::string a = TempDirectory() + "/a.npz", b = TempDirectory() + "/b.npz", c = TempDirectory() + "/c.npz";
  const ClientRun run1 = RunClient(Generate(a));
  ASSERT_EQ(run1.exit_code, 0) << run1.err;
  const ClientRun run2 = RunClient(Generate(b));
  ASSERT_EQ(run2.exit_code, 0) << run2.err;
  std::vector<std::string> other = Generate(c);
  other[other.size() - 3] = "8";  // --seed 8
  const ClientRun run3 = RunClient(other);
  ASSERT_EQ(run3.exit_code, 0) << run3.err;
  absl::StatusOr<MeshMotion> ma = ReadMotionNpz(a), mb = ReadMotionNpz(b), mc = ReadMotionNpz(c);
  ASSERT_TRUE(ma.ok() && mb.ok() && mc.ok());
  EXPECT_TRUE(ma->vertices == mb->vertices);
  EXPECT_FALSE(ma->vertices == mc->vertices);
  EXPECT_EQ(ma->joint_names.size(), 24u);

  const std::string bvh_path = TempDirectory() + "/walk.bvh";
  const ClientRun run4 = RunClient(Generate(bvh_path));
  ASSERT_EQ(run4.exit_code, 0) << run4.err;
  absl::StatusOr<BvhMotion> bvh = ReadBvh(bvh_path);
  ASSERT_TRUE(bvh.ok()) << bvh.status();
  EXPECT_EQ(bvh->num_frames(), 30);
  // Joints re-imported from the BVH lie where the streamed ones are (within 1 cm).
  double worst = 0;
  for (int f = 0; f < 30; ++f) {
    const std::vector<Eigen::Vector3d> p = BvhGlobalPositions(*bvh, f);
    for (int j = 0; j < 24; ++j) {
      const Eigen::Vector3d expected = ma->joints.block<1, 3>(f, 3 * j).transpose().cast<double>();
      worst = std::max(worst, (p[bvh->FindJoint(ma->joint_names[j])] / 100.0 - expected).norm());
    }
  }
  std::printf("worst joint distance after a BVH round trip: %.2f mm\n", 1000 * worst);
  EXPECT_LT(worst, 0.01);

  const std::string dir = TempDirectory() + "/walk_obj";
  const ClientRun run5 = RunClient(Generate(dir));
  ASSERT_EQ(run5.exit_code, 0) << run5.err;
  EXPECT_TRUE(std::filesystem::exists(dir + "/frame_029.obj"));
}

TEST(SmdClient, BodiesByMeshAndByShape) {
  const std::string mesh = TempDirectory() + "/bad.obj";
  std::ofstream(mesh) << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  ClientRun r = RunClient(Generate(TempDirectory() + "/x.npz", {"--mesh", mesh}));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("--mesh " + mesh + ": 3 vertices, the model's body has 6942"), std::string::npos) << r.err;
  r = RunClient(Generate(TempDirectory() + "/x.npz", {"--mesh", TempDirectory() + "/missing.obj"}));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("missing.obj"), std::string::npos) << r.err;
  r = RunClient(Generate(TempDirectory() + "/tall.npz", {"--shape", "stature=2,mass=-1"}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = RunClient(Generate(TempDirectory() + "/x.npz", {"--shape", "height=2"}));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("no component \"height\""), std::string::npos) << r.err;
  // Out of the component's range: the server names the field.
  r = RunClient(Generate(TempDirectory() + "/x.npz", {"--shape", "stature=9"}));
  EXPECT_EQ(r.exit_code, 13);
  EXPECT_NE(r.err.find("body.shape.values[0]"), std::string::npos) << r.err;
}

TEST(SmdClient, EachFailureHasItsMessageAndExitStatus) {
  ClientRun r = RunClient({"generate", "--server", Server().address(), "--action", "dance", "--out",
                           TempDirectory() + "/x.npz"});
  EXPECT_EQ(r.exit_code, 13);  // 10 + INVALID_ARGUMENT
  EXPECT_NE(r.err.find("INVALID_ARGUMENT"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("unknown action \"dance\""), std::string::npos) << r.err;
  // A server of its own: one that has measured its steps (the shared one, once other tests
  // in this process have used it) refuses a deadline it cannot meet at once, with
  // RESOURCE_EXHAUSTED (the server tests cover that); a new one admits the request and the
  // deadline passes while it runs.
  ServerProcess unmeasured({"--model", BundledModel()});
  ASSERT_TRUE(unmeasured.Start()) << unmeasured.error();
  r = RunClient({"generate", "--server", unmeasured.address(), "--action", "jump", "--frames", "60",
                 "--deadline", "0.02", "--out", TempDirectory() + "/x.npz"});
  EXPECT_EQ(r.exit_code, 14) << r.err;  // DEADLINE_EXCEEDED
  EXPECT_NE(r.err.find("raise --deadline"), std::string::npos) << r.err;
  // A port nothing listens on.
  r = RunClient({"info", "--server", "127.0.0.1:1", "--deadline", "5"});
  EXPECT_TRUE(r.exit_code == 24 || r.exit_code == 14) << r.exit_code << " " << r.err;  // UNAVAILABLE
  EXPECT_NE(r.err.find("127.0.0.1:1"), std::string::npos) << r.err;
  r = RunClient({"generate", "--server", Server().address(), "--out", TempDirectory() + "/x.npz"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("exactly one of --text and --action"), std::string::npos) << r.err;
  r = RunClient({"generate", "--server", Server().address(), "--text", "a person walks forward"});
  EXPECT_NE(r.exit_code, 0);  // --out is required (CLI11's usage error)
  EXPECT_NE(r.err.find("--out"), std::string::npos) << r.err;
}

TEST(SmdClient, TokensAreSentAndTheirAbsenceExplained) {
  const std::string token = TempDirectory() + "/token";
  std::ofstream(token) << "s3cret\n";
  ServerProcess guarded({"--model", BundledModel(), "--auth_token_file", token});
  ASSERT_TRUE(guarded.Start()) << guarded.error();
  ClientRun r = RunClient({"info", "--server", guarded.address()});
  EXPECT_EQ(r.exit_code, 26) << r.err;  // UNAUTHENTICATED
  EXPECT_NE(r.err.find("--token-file"), std::string::npos) << r.err;
  r = RunClient({"info", "--server", guarded.address(), "--token-file", token});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  // Health stays open for probes.
  EXPECT_EQ(RunClient({"health", "--server", guarded.address()}).exit_code, 0);
  EXPECT_EQ(guarded.Terminate(), 0);
}

TEST(SmdClient, MutualTls) {
  const testing::Certificates c = testing::MakeCertificates();
  ASSERT_TRUE(c.ok) << c.log();
  ServerProcess server({"--model", BundledModel(), "--tls_cert", c.dir + "/server.pem", "--tls_key",
                        c.dir + "/server.key", "--tls_client_ca", c.dir + "/ca.pem"});
  ASSERT_TRUE(server.Start()) << server.error();
  const std::vector<std::string> tls = {"--tls-ca", c.dir + "/ca.pem", "--tls-cert", c.dir + "/client.pem",
                                        "--tls-key", c.dir + "/client.key"};
  std::vector<std::string> args = {"generate", "--server", server.address(), "--action", "wave", "--frames", "16",
                                   "--steps", "3", "--out", TempDirectory() + "/tls.npz"};
  args.insert(args.end(), tls.begin(), tls.end());
  ClientRun r = RunClient(args);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  // Without a client certificate, or in plaintext, the server does not answer.
  r = RunClient({"info", "--server", server.address(), "--tls-ca", c.dir + "/ca.pem", "--deadline", "10"});
  EXPECT_GE(r.exit_code, 10) << r.err;
  r = RunClient({"info", "--server", server.address(), "--deadline", "10"});
  EXPECT_GE(r.exit_code, 10) << r.err;
  r = RunClient({"info", "--server", server.address(), "--tls-cert", c.dir + "/client.pem"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("--tls-cert and --tls-key go together"), std::string::npos) << r.err;
  EXPECT_EQ(server.Terminate(), 0);
}

TEST(SmdClient, InfoAndHealth) {
  ClientRun r = RunClient({"info", "--server", Server().address()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("actions      walk, run, jump"), std::string::npos) << r.out;
  r = RunClient({"info", "--json", "--server", Server().address()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json info = nlohmann::json::parse(r.out);
  EXPECT_EQ(info["num_vertices"], 6942);
  r = RunClient({"health", "--server", Server().address()});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("SERVING"), std::string::npos) << r.out;
  r = RunClient({"health", "--server", Server().address(), "--service", "smd.v1.MotionService"});
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
}

// The counts bench reports are the calls the server saw (its own smd_requests_total).
TEST(SmdClient, BenchCountsMatchTheServersMetrics) {
  ServerProcess server({"--model", BundledModel()});
  ASSERT_TRUE(server.Start()) << server.error();
  const std::string mix = TempDirectory() + "/mix.jsonl";
  std::ofstream(mix) << "{\"text\": \"a person walks forward\", \"frames\": 20, \"steps\": 4}\n"
                        "{\"action\": \"jump\", \"shape\": \"stature=1\", \"frames\": 16, \"steps\": 3, \"seed\": 2}\n"
                        "{\"action\": \"dance\", \"frames\": 16}\n";
  const std::string json = TempDirectory() + "/bench.json";
  ClientRun r = RunClient({"bench", "--server", server.address(), "--concurrency", "3", "--requests", "7",
                           "--mix", mix, "--json", json});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("closed loop, concurrency 3, 7 calls"), std::string::npos) << r.out;
  nlohmann::json report = nlohmann::json::parse(ReadAll(json));
  // Calls 2 and 5 of the round-robin ask for "dance", no action of the model's.
  EXPECT_EQ(report["requests"], 7);
  EXPECT_EQ(report["ok"], 5);
  EXPECT_EQ(report["errors"]["INVALID_ARGUMENT"], 2);
  EXPECT_GT(report["latency_seconds"]["p50"].get<double>(), 0.0);
  EXPECT_GE(report["latency_seconds"]["p99"].get<double>(), report["latency_seconds"]["p50"].get<double>());
  std::map<std::string, double> metrics = Scrape(server.metrics_port());
  EXPECT_DOUBLE_EQ(metrics["smd_requests_total{code=\"OK\"}"], 5);
  EXPECT_DOUBLE_EQ(metrics["smd_requests_total{code=\"INVALID_ARGUMENT\"}"], 2);

  r = RunClient({"bench", "--server", server.address(), "--rate", "8", "--requests", "5", "--frames", "16",
                 "--steps", "3", "--json", "-"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  report = nlohmann::json::parse(r.out);
  EXPECT_EQ(report["mode"], "open");
  EXPECT_EQ(report["ok"], 5);
  EXPECT_DOUBLE_EQ(Scrape(server.metrics_port())["smd_requests_total{code=\"OK\"}"], 10);
  EXPECT_EQ(server.Terminate(), 0);
}

}  // namespace
}  // namespace smd
