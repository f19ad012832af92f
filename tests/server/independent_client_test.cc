// The API as a client outside this project sees it: a Python program whose stubs are
// generated from the .proto files (tests/server/python/independent_client.py) calls a
// real server: health, reflection, and 16 concurrent generations.
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "tests/server/motion_call.h"
#include "tests/server/server_process.h"
#include "tests/testing/shared_data.h"

namespace smd {
namespace {

// Debian's python3 with python3-grpcio (a pyenv python on PATH would not have it).
bool PythonGrpcAvailable() {
  return std::system("/usr/bin/python3 -c 'import grpc, google.protobuf' > /dev/null 2>&1") == 0 &&
         std::filesystem::exists("/usr/bin/grpc_python_plugin");
}

TEST(IndependentClient, PythonClientFromTheProtoServesSixteenConcurrentCalls) {
  if (!PythonGrpcAvailable()) {
    if (testing::InCi()) FAIL() << "python3-grpcio or grpc_python_plugin missing (scripts/install-deps.sh)";
    GTEST_SKIP() << "python3-grpcio or grpc_python_plugin not installed (scripts/install-deps.sh)";
  }
  testing::ServerProcess server({"--model", testing::BundledModel()});
  ASSERT_TRUE(server.Start()) << server.error();
  const std::string work = ::testing::TempDir() + "/independent_client_" + std::to_string(getpid());
  std::filesystem::remove_all(work);
  const std::string source = SMD_SOURCE_DIR;
  const std::string command = "/usr/bin/python3 " + source + "/tests/server/python/independent_client.py" +
                              " --address " + server.address() + " --proto-dir " + source + "/proto" +
                              " --work-dir " + work + " --concurrency 16";
  EXPECT_EQ(std::system(command.c_str()), 0) << command;
}

}  // namespace
}  // namespace smd
