// A real smd-server process for integration tests: started on a free loopback port with
// the given flags, stopped with SIGTERM (or killed) at the end.
//
//   ServerProcess server({"--model", path});          // gRPC and /metrics on free ports
//   ASSERT_TRUE(server.Start()) << server.error();
//   auto stub = smd::v1::MotionService::NewStub(server.Channel());
//   EXPECT_EQ(server.Terminate(), 0);  // SIGTERM, then the exit status
#ifndef SMD_TESTS_SERVER_SERVER_PROCESS_H_
#define SMD_TESTS_SERVER_SERVER_PROCESS_H_

#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include <grpcpp/grpcpp.h>

#include "grpc/health/v1/health.grpc.pb.h"

namespace smd::testing {

// The standard health check of the server behind `channel` (the whole server), or
// UNKNOWN when the call fails.
inline grpc::health::v1::HealthCheckResponse::ServingStatus HealthOf(const std::shared_ptr<grpc::Channel>& channel) {
  auto stub = grpc::health::v1::Health::NewStub(channel);
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
  grpc::health::v1::HealthCheckResponse response;
  if (!stub->Check(&context, {}, &response).ok()) return grpc::health::v1::HealthCheckResponse::UNKNOWN;
  return response.status();
}

// fork + exec of `args` with `environment` ("NAME=value") added; stdout to `stdout_fd` (-1:
// inherited; the child's copy of it is closed in the parent), stderr to `stderr_path`
// (empty: inherited). The child dies with the test process, however that ends (a shared
// server is never destroyed; a crashed or killed test must not leave it running).
inline pid_t Spawn(std::vector<std::string> args, std::vector<std::string> environment, int stdout_fd,
                   const std::string& stderr_path) {
  const pid_t pid = fork();
  if (pid == 0) {
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (stdout_fd >= 0) {
      dup2(stdout_fd, STDOUT_FILENO);
      close(stdout_fd);
    }
    if (!stderr_path.empty()) {
      FILE* log = std::fopen(stderr_path.c_str(), "w");
      if (log != nullptr) dup2(fileno(log), STDERR_FILENO);
    }
    for (std::string& e : environment) putenv(e.data());
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

class ServerProcess {
 public:
  // `environment`: "NAME=value" entries added to the server's environment; `stderr_path`:
  // where its log goes (empty: the test's stderr).
  explicit ServerProcess(std::vector<std::string> flags, std::vector<std::string> environment = {},
                         std::string stderr_path = "")
      : flags_(std::move(flags)), environment_(std::move(environment)), stderr_path_(std::move(stderr_path)) {}
  ~ServerProcess() {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
    if (out_ != nullptr) fclose(out_);
  }

  // Starts the binary and waits (up to 60 s) for its "listening on ... port N" line.
  bool Start() {
    int pipe_fds[2];
    if (pipe(pipe_fds) != 0) return Fail("pipe failed");
    std::vector<std::string> args = {SMD_SERVER_BINARY, "--address", "127.0.0.1:0",
                                     "--metrics_address", "127.0.0.1:0"};
    args.insert(args.end(), flags_.begin(), flags_.end());
    pid_ = Spawn(args, environment_, pipe_fds[1], stderr_path_);
    if (pid_ < 0) return Fail("fork failed");
    close(pipe_fds[1]);
    out_ = fdopen(pipe_fds[0], "r");
    char line[512];
    while (fgets(line, sizeof line, out_) != nullptr) {
      int port = 0;
      if (std::sscanf(line, "smd-server metrics on %*s port %d", &port) == 1) metrics_port_ = port;
      if (std::sscanf(line, "smd-server listening on %*s port %d", &port) == 1) {
        port_ = port;
        return true;
      }
    }
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = -1;
    return Fail("the server exited before listening (exit status " + std::to_string(WEXITSTATUS(status)) + ")");
  }

  std::string address() const { return "127.0.0.1:" + std::to_string(port_); }
  int metrics_port() const { return metrics_port_; }  // 0 if the server exports none
  std::shared_ptr<grpc::Channel> Channel(
      std::shared_ptr<grpc::ChannelCredentials> credentials = grpc::InsecureChannelCredentials()) const {
    grpc::ChannelArguments args;
    args.SetMaxReceiveMessageSize(64 << 20);
    return grpc::CreateCustomChannel(address(), credentials, args);
  }

  // SIGTERM and the exit status (-1 if it had to be killed after `timeout`).
  int Terminate(std::chrono::seconds timeout = std::chrono::seconds(60)) {
    if (pid_ <= 0) return -1;
    kill(pid_, SIGTERM);
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < until) {
      int status = 0;
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return -1;
  }

  // SIGKILL, as a crash or an evicted pod: no drain.
  void Kill() {
    if (pid_ <= 0) return;
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
    pid_ = -1;
  }

  int port() const { return port_; }
  // The server's process id while it runs (-1 before Start and after Terminate or Kill).
  pid_t pid() const { return pid_; }
  const std::string& error() const { return error_; }

 private:
  bool Fail(std::string message) {
    error_ = std::move(message);
    return false;
  }

  std::vector<std::string> flags_, environment_;
  std::string stderr_path_;
  pid_t pid_ = -1;
  FILE* out_ = nullptr;
  int port_ = 0, metrics_port_ = 0;
  std::string error_;
};

}  // namespace smd::testing

#endif  // SMD_TESTS_SERVER_SERVER_PROCESS_H_
