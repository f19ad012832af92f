// The subcommands of the offline `smd` tool. Each Add*Command registers its options on
// `app` and a callback that runs it; the process exit code is set through `exit_code`.
#ifndef SMD_TOOLS_SMD_COMMANDS_H_
#define SMD_TOOLS_SMD_COMMANDS_H_

#include <string>

#include <CLI/CLI.hpp>

#include "absl/status/status.h"

namespace smd {
struct GenerateOptions;
}  // namespace smd

namespace smd::tools {

// Where cached artefacts (spectral bases) live: $SMD_CACHE_DIR, else
// $XDG_CACHE_HOME/smd, else ~/.cache/smd.
std::string DefaultCacheDirectory();

// Logs a failed command's status and sets the process exit code to 1; nothing if OK.
void ReportStatus(const absl::Status& status, int* exit_code);

// Applies smd generate's and smd eval's --sampler, --steps and --guidance-* over `options`
// (which start as the bundle's defaults, DefaultGenerateOptions): an empty sampler, 0 steps
// and a negative scale keep the default. INVALID_ARGUMENT naming the option for an unknown
// sampler.
absl::Status OverrideSampling(const std::string& sampler, int steps, float guidance_dynamic,
                              float guidance_shape, GenerateOptions* options);

void AddBasisCommand(CLI::App& app, int* exit_code);
void AddDataCommand(CLI::App& app, int* exit_code);
void AddBodyCommand(CLI::App& app, int* exit_code);
void AddTrainCommands(CLI::App& app, int* exit_code);  // train-shape, train
void AddGenerateCommand(CLI::App& app, int* exit_code);
void AddEvalCommand(CLI::App& app, int* exit_code);  // eval shape, eval motion, eval denoise
// Register `motion` and `denoise` under the `eval` subcommand
// (tools/smd/eval_motion_command.cc, tools/smd/eval_denoise_command.cc).
void AddEvalMotionCommand(CLI::App& eval, int* exit_code);
void AddEvalDenoiseCommand(CLI::App& eval, int* exit_code);
void AddTrainEvaluatorCommand(CLI::App& app, int* exit_code);
void AddModelCommand(CLI::App& app, int* exit_code);  // model defaults

}  // namespace smd::tools

#endif  // SMD_TOOLS_SMD_COMMANDS_H_
