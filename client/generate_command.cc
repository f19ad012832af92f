// `smd-client generate`: one motion from a server, written as .glb, .npz, .bvh or an OBJ
// sequence, with a progress bar fed by the server's Progress messages.
//
//   smd-client generate --server localhost:50051 --mesh body.obj \
//       --text "a person walks forward" --seconds 4 --seed 1 --out walk.glb
#include <cstdio>

#include "absl/strings/str_cat.h"
#include "client/call_status.h"
#include "client/commands.h"
#include "client/motion_call.h"
#include "client/progress_bar.h"
#include "core/export/motion_export.h"
#include "core/util/status_macros.h"

namespace smd::client {
namespace {

struct GenerateArgs {
  MotionRequestArgs motion;
  std::string out;
};

absl::Status Generate(const ConnectionOptions& options, const GenerateArgs& args) {
  SMD_ASSIGN_OR_RETURN(Connection connection, Connection::Create(options));
  v1::ModelInfo info;
  v1::Body body;
  SMD_RETURN_IF_ERROR(FetchModel(connection, &info, &body));
  SMD_ASSIGN_OR_RETURN(v1::GenerateMotionRequest request, BuildRequest(args.motion, info, body));
  ProgressBar bar(stderr);
  absl::StatusOr<StreamedMotion> streamed = RunGenerateMotion(
      connection, request, [&](const v1::Progress& p) { bar.Update(p.step(), p.steps()); });
  bar.Finish();
  SMD_RETURN_IF_ERROR(streamed.status());
  // What the server served other than asked (words mapped through WordNet, words it does
  // not know): the user should see it beside the motion.
  for (const std::string& warning : streamed->accepted.warnings()) std::fprintf(stderr, "warning: %s\n", warning.c_str());
  SMD_ASSIGN_OR_RETURN(MeshMotion motion, ToMeshMotion(*streamed, body, info.fps()));
  SMD_RETURN_IF_ERROR(WriteMotion(motion, args.out));
  std::printf("wrote %s: %d frames at %.0f fps, seed %llu, %d steps, %.2f s (queued %.2f s)\n",
              args.out.c_str(), motion.num_frames(), motion.fps,
              static_cast<unsigned long long>(streamed->done.seed()), streamed->done.steps(),
              streamed->total_seconds, streamed->done.queue_seconds());
  return absl::OkStatus();
}

}  // namespace

void AddGenerateCommand(CLI::App& app, const ConnectionOptions* connection, int* exit_code) {
  auto args = std::make_shared<GenerateArgs>();
  CLI::App* cmd = app.add_subcommand("generate", "generate one motion and write it to a file");
  AddMotionFlags(cmd, &args->motion);
  cmd->add_option("--out", args->out, kMotionOutputHelp)->required();
  cmd->callback([connection, args, exit_code] { *exit_code = Report(Generate(*connection, *args)); });
}

}  // namespace smd::client
