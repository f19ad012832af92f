// `smd-client bench`: load a live server and report what it sustains.
//
//   smd-client bench --server localhost:50051 --concurrency 8 --requests 64
//   smd-client bench --rate 2 --requests 40 --mix mix.jsonl --json report.json
//
// A mix file has one JSON object per line, each a request in generate's terms:
//   {"text": "a person walks forward", "frames": 60, "steps": 20}
//   {"action": "jump", "shape": "stature=1.5", "sampler": "ddpm", "steps": 50, "seed": 3}
//   {"text": "a person waves", "mesh": "bodies/tall.obj"}
// Keys: text | action, mesh | shape, frames | seconds, seed, sampler, steps,
// guidance_dynamic, guidance_shape. Without --mix, the motion flags give a one-item mix.
#include <algorithm>
#include <cstdio>
#include <iterator>
#include <sstream>

#include <nlohmann/json.hpp>

#include "absl/strings/str_cat.h"
#include "client/call_status.h"
#include "client/commands.h"
#include "client/load_test.h"
#include "core/util/file_util.h"
#include "core/util/status_macros.h"

namespace smd::client {
namespace {

struct BenchArgs {
  MotionRequestArgs motion;
  std::string mix;
  LoadTestOptions load;
  std::string json;  // file for the JSON report; "-": stdout instead of the table
};

absl::StatusOr<MotionRequestArgs> ParseMixLine(const std::string& line, const std::string& where) {
  const nlohmann::json j = nlohmann::json::parse(line, nullptr, /*allow_exceptions=*/false);
  if (!j.is_object()) return absl::InvalidArgumentError(absl::StrCat(where, ": not a JSON object"));
  static const char* kKeys[] = {"text", "action", "mesh", "shape", "frames", "seconds", "seed",
                                "sampler", "steps", "guidance_dynamic", "guidance_shape"};
  for (const auto& [key, value] : j.items()) {
    if (std::find(std::begin(kKeys), std::end(kKeys), key) == std::end(kKeys)) {
      return absl::InvalidArgumentError(absl::StrCat(where, ": unknown key \"", key, "\""));
    }
  }
  MotionRequestArgs a;
  try {
    a.text = j.value("text", "");
    a.action = j.value("action", "");
    a.mesh = j.value("mesh", "");
    a.shape = j.value("shape", "");
    a.frames = j.value("frames", 0);
    a.seconds = j.value("seconds", 0.0);
    if (j.contains("seed")) a.seed = j["seed"].get<uint64_t>();
    a.sampler = j.value("sampler", "");
    a.steps = j.value("steps", 0);
    if (j.contains("guidance_dynamic")) a.guidance_dynamic = j["guidance_dynamic"].get<float>();
    if (j.contains("guidance_shape")) a.guidance_shape = j["guidance_shape"].get<float>();
  } catch (const nlohmann::json::exception& e) {
    return absl::InvalidArgumentError(absl::StrCat(where, ": ", e.what()));
  }
  return a;
}

absl::Status Bench(const ConnectionOptions& options, BenchArgs args) {
  if ((args.load.concurrency > 0) == (args.load.rate > 0)) {
    return absl::InvalidArgumentError("give exactly one of --concurrency N (closed loop) and --rate R (open loop)");
  }
  if (args.load.requests <= 0) return absl::InvalidArgumentError("--requests must be positive");
  SMD_ASSIGN_OR_RETURN(Connection connection, Connection::Create(options));
  v1::ModelInfo info;
  v1::Body body;
  SMD_RETURN_IF_ERROR(FetchModel(connection, &info, &body));
  std::vector<MotionRequestArgs> items;
  if (args.mix.empty()) {
    if (args.motion.text.empty() && args.motion.action.empty()) args.motion.text = "a person walks forward";
    items.push_back(args.motion);
  } else {
    SMD_ASSIGN_OR_RETURN(std::string text, ReadFileToString(args.mix));
    std::istringstream lines(text);
    std::string line;
    for (int n = 1; std::getline(lines, line); ++n) {
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
      SMD_ASSIGN_OR_RETURN(MotionRequestArgs a, ParseMixLine(line, absl::StrCat(args.mix, ":", n)));
      items.push_back(a);
    }
    if (items.empty()) return absl::InvalidArgumentError(absl::StrCat("--mix ", args.mix, ": no requests"));
  }
  std::vector<v1::GenerateMotionRequest> mix;
  for (const MotionRequestArgs& a : items) {
    SMD_ASSIGN_OR_RETURN(v1::GenerateMotionRequest r, BuildRequest(a, info, body));
    mix.push_back(std::move(r));
  }
  std::fprintf(stderr, "bench: %d calls, %zu request kinds, %s\n", args.load.requests, mix.size(),
               args.load.concurrency > 0 ? absl::StrCat("concurrency ", args.load.concurrency).c_str()
                                         : absl::StrCat(args.load.rate, " calls/s").c_str());
  const LoadTestReport report = RunLoadTest(connection, mix, args.load);
  if (args.json == "-") {
    std::printf("%s", report.Json().c_str());
  } else {
    std::printf("%s", report.Table().c_str());
    if (!args.json.empty()) SMD_RETURN_IF_ERROR(WriteFileAtomically(args.json, report.Json()));
  }
  return absl::OkStatus();
}

}  // namespace

void AddBenchCommand(CLI::App& app, const ConnectionOptions* connection, int* exit_code) {
  auto args = std::make_shared<BenchArgs>();
  CLI::App* cmd = app.add_subcommand("bench", "load a live server and report throughput and latency");
  AddMotionFlags(cmd, &args->motion);
  cmd->add_option("--concurrency", args->load.concurrency, "closed loop: this many callers, each waiting for its answer");
  cmd->add_option("--rate", args->load.rate, "open loop: start this many calls per second, answered or not");
  cmd->add_option("--requests", args->load.requests, "calls in all")->required();
  cmd->add_option("--mix", args->mix, "JSON-lines file of requests, used round-robin");
  cmd->add_option("--json", args->json, "also write the report as JSON to this file ('-': JSON on stdout only)");
  cmd->callback([connection, args, exit_code] { *exit_code = Report(Bench(*connection, *args)); });
}

}  // namespace smd::client
