#include "tools/smd/capture_sources.h"

#include <filesystem>
#include <map>

#include "core/data/file_sources.h"
#include "core/motion/joint_mapping.h"
#include "core/motion/motion_descriptions.h"
#include "core/util/status_macros.h"

namespace smd::tools {

void AddCaptureOptions(CLI::App* cmd, CaptureArgs* args) {
  cmd->add_option("--bvh-dir", args->bvh_dirs, "real capture: a directory of .bvh files (repeatable)");
  cmd->add_option("--descriptions", args->descriptions,
                  "real capture: clip descriptions TSV, for the --bvh-dir folders without their own "
                  "descriptions.tsv");
  cmd->add_option("--captions", args->captions,
                  "real capture: human-written captions TSV (clip, caption), added to the clips' own");
  cmd->add_option("--mapping", args->mappings,
                  "real capture: joint mapping JSON (repeatable; each clip takes the one that fits it)");
}

std::string FolderDescriptions(const std::string& dir, const std::string& fallback) {
  const std::string own = (std::filesystem::path(dir) / "descriptions.tsv").string();
  return std::filesystem::exists(own) ? own : fallback;
}

absl::StatusOr<std::vector<std::unique_ptr<MotionSource>>> OpenCaptureSources(const BodyModel& body,
                                                                              const CaptureArgs& args) {
  std::vector<std::unique_ptr<MotionSource>> sources;
  if (args.bvh_dirs.empty()) return sources;
  if (args.mappings.empty()) return absl::InvalidArgumentError("--bvh-dir needs --mapping FILE.json");
  std::vector<JointMapping> mappings;
  for (const std::string& file : args.mappings) {
    SMD_ASSIGN_OR_RETURN(JointMapping mapping, ReadJointMapping(file));
    mappings.push_back(std::move(mapping));
  }
  auto human = std::make_shared<std::map<std::string, std::string>>();
  if (!args.captions.empty()) {
    SMD_ASSIGN_OR_RETURN(*human, ReadDescriptionsTsv(args.captions));
  }
  for (const std::string& dir : args.bvh_dirs) {
    RetargetOptions o;
    o.drop_first_frame = true;  // the CMU conversions start with a T-pose frame
    const std::string descriptions = FolderDescriptions(dir, args.descriptions);
    SMD_ASSIGN_OR_RETURN(std::unique_ptr<BvhDirectorySource> bvh,
                         BvhDirectorySource::Create(body, dir, mappings, descriptions, o));
    const int64_t n = bvh->num_clips();
    std::shared_ptr<const BvhDirectorySource> files(std::move(bvh));
    sources.push_back(std::make_unique<CallbackMotionSource>(
        files->name(), n, [files, human](int64_t i) -> absl::StatusOr<MotionClip> {
          SMD_ASSIGN_OR_RETURN(MotionClip clip, files->Clip(i));
          const std::string stem = std::filesystem::path(clip.id).filename().string();
          if (auto it = human->find(stem); it != human->end()) clip.captions.push_back(it->second);
          return clip;
        }));
  }
  return sources;
}

}  // namespace smd::tools
