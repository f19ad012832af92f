// smd: the offline command-line tool (spectral bases now; bodies, data, training and
// generation as they land). `smd --help` lists the subcommands.
#include <cstdlib>
#include <string>

#include <CLI/CLI.hpp>

#include "core/util/blas_info.h"
#include "core/util/malloc_tuning.h"
#include "spdlog/spdlog.h"
#include "tools/smd/commands.h"

namespace smd::tools {

std::string DefaultCacheDirectory() {
  if (const char* dir = std::getenv("SMD_CACHE_DIR"); dir != nullptr && *dir != '\0') return dir;
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg != nullptr && *xdg != '\0') {
    return std::string(xdg) + "/smd";
  }
  if (const char* home = std::getenv("HOME"); home != nullptr && *home != '\0') {
    return std::string(home) + "/.cache/smd";
  }
  return ".smd-cache";
}

void ReportStatus(const absl::Status& status, int* exit_code) {
  if (status.ok()) return;
  spdlog::error("{}", std::string(status.message()));
  *exit_code = 1;
}

}  // namespace smd::tools

int main(int argc, char** argv) {
  smd::TuneMallocForLargeTensors();
  CLI::App app{"smd: shape-conditioned motion diffusion, offline tools"};
  app.require_subcommand(1);
  std::string log_level = "info";
  app.add_option("--log-level", log_level, "trace|debug|info|warn|error")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}));
  int exit_code = 0;
  smd::tools::AddBasisCommand(app, &exit_code);
  smd::tools::AddDataCommand(app, &exit_code);
  smd::tools::AddBodyCommand(app, &exit_code);
  smd::tools::AddTrainCommands(app, &exit_code);
  smd::tools::AddGenerateCommand(app, &exit_code);
  smd::tools::AddEvalCommand(app, &exit_code);
  smd::tools::AddTrainEvaluatorCommand(app, &exit_code);
  smd::tools::AddModelCommand(app, &exit_code);
  app.parse_complete_callback([&] {
    spdlog::set_level(spdlog::level::from_str(log_level));
    spdlog::set_pattern("[%H:%M:%S.%e] [%^%l%$] %v");
    smd::LogBlasInfo();
  });
  CLI11_PARSE(app, argc, argv);
  return exit_code;
}
