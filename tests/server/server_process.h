// A real smd-server process for integration tests: started on a free loopback port with
// the given flags, stopped with SIGTERM (or killed) at the end.
//
//   ServerProcess server({"--model", path});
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

namespace smd::testing {

class ServerProcess {
 public:
  explicit ServerProcess(std::vector<std::string> flags) : flags_(std::move(flags)) {}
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
    pid_ = fork();
    if (pid_ < 0) return Fail("fork failed");
    if (pid_ == 0) {
      // The server dies with the test process, however that ends (a shared server is
      // never destroyed; a crashed or killed test must not leave it running).
      prctl(PR_SET_PDEATHSIG, SIGKILL);
      dup2(pipe_fds[1], STDOUT_FILENO);
      close(pipe_fds[0]);
      close(pipe_fds[1]);
      std::vector<std::string> args = {SMD_SERVER_BINARY, "--address", "127.0.0.1:0"};
      args.insert(args.end(), flags_.begin(), flags_.end());
      std::vector<char*> argv;
      for (std::string& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      execv(argv[0], argv.data());
      _exit(127);
    }
    close(pipe_fds[1]);
    out_ = fdopen(pipe_fds[0], "r");
    char line[512];
    while (fgets(line, sizeof line, out_) != nullptr) {
      int port = 0;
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
  std::shared_ptr<grpc::Channel> Channel() const {
    grpc::ChannelArguments args;
    args.SetMaxReceiveMessageSize(64 << 20);
    return grpc::CreateCustomChannel(address(), grpc::InsecureChannelCredentials(), args);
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

  const std::string& error() const { return error_; }

 private:
  bool Fail(std::string message) {
    error_ = std::move(message);
    return false;
  }

  std::vector<std::string> flags_;
  pid_t pid_ = -1;
  FILE* out_ = nullptr;
  int port_ = 0;
  std::string error_;
};

}  // namespace smd::testing

#endif  // SMD_TESTS_SERVER_SERVER_PROCESS_H_
