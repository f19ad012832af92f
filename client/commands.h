// smd-client's subcommands, each registered on the CLI11 app by its own file. `connection`
// holds the flags every subcommand shares (--server, TLS, token, deadline); a command
// stores its exit status (client/call_status.h) in *exit_code.
#ifndef SMD_CLIENT_COMMANDS_H_
#define SMD_CLIENT_COMMANDS_H_

#include <CLI/CLI.hpp>

#include "client/connection.h"
#include "client/motion_request.h"

namespace smd::client {

void AddGenerateCommand(CLI::App& app, const ConnectionOptions* connection, int* exit_code);  // generate_command.cc
void AddInfoCommands(CLI::App& app, const ConnectionOptions* connection, int* exit_code);     // info_command.cc: info, health
void AddBenchCommand(CLI::App& app, const ConnectionOptions* connection, int* exit_code);     // bench_command.cc

// The flags that describe one motion (body, condition, length, sampler), shared by
// generate and bench.
void AddMotionFlags(CLI::App* command, MotionRequestArgs* args);

// Prints a failed status the way every command does and returns its exit status.
int Report(const absl::Status& status);

// GetModelInfo and GetBody, which generate and bench need before building requests.
absl::Status FetchModel(const Connection& connection, v1::ModelInfo* info, v1::Body* body);

}  // namespace smd::client

#endif  // SMD_CLIENT_COMMANDS_H_
