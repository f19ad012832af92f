#include "core/data/file_sources.h"

#include "core/motion/bvh.h"

#include <algorithm>
#include <filesystem>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "core/motion/motion_descriptions.h"
#include "core/util/status_macros.h"

namespace smd {
namespace {

std::vector<std::string> ListFiles(const std::string& directory, absl::string_view extension) {
  std::vector<std::string> files;
  std::error_code ec;
  for (auto it = std::filesystem::recursive_directory_iterator(directory, ec);
       !ec && it != std::filesystem::recursive_directory_iterator(); it.increment(ec)) {
    if (it->is_regular_file() && absl::EndsWithIgnoreCase(it->path().string(), extension)) {
      files.push_back(it->path().string());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace

absl::StatusOr<std::unique_ptr<BvhDirectorySource>> BvhDirectorySource::Create(
    const BodyModel& body, const std::string& directory, std::vector<JointMapping> mappings,
    const std::string& descriptions_path, RetargetOptions options) {
  if (mappings.empty()) return absl::InvalidArgumentError("bvh source: no joint mapping given");
  std::unique_ptr<BvhDirectorySource> source(
      new BvhDirectorySource(body, std::move(mappings), std::move(options)));
  source->files_ = ListFiles(directory, ".bvh");
  if (source->files_.empty()) {
    return absl::NotFoundError(absl::StrCat(directory, ": no .bvh files"));
  }
  if (!descriptions_path.empty()) {
    SMD_ASSIGN_OR_RETURN(source->descriptions_, ReadDescriptionsTsv(descriptions_path));
  }
  return source;
}

absl::StatusOr<MotionClip> BvhDirectorySource::Clip(int64_t index) const {
  if (index < 0 || index >= num_clips()) {
    return absl::OutOfRangeError(absl::StrCat("bvh clip ", index, " of ", num_clips()));
  }
  const std::string& path = files_[static_cast<size_t>(index)];
  // The skeleton decides the mapping; parsing twice (here and in ImportBvhFile) costs
  // milliseconds against the retargeting and posing that follow.
  SMD_ASSIGN_OR_RETURN(BvhMotion bvh, ReadBvh(path));
  absl::StatusOr<const JointMapping*> mapping = ChooseJointMapping(mappings_, bvh, body_);
  if (!mapping.ok()) {
    return absl::Status(mapping.status().code(), absl::StrCat(path, ": ", mapping.status().message()));
  }
  return ImportBvhFile(path, body_, **mapping, options_,
                       descriptions_.empty() ? nullptr : &descriptions_);
}

absl::StatusOr<std::unique_ptr<AmassDirectorySource>> AmassDirectorySource::Create(
    const BodyModel& body, const std::string& directory, AmassOptions options) {
  std::unique_ptr<AmassDirectorySource> source(new AmassDirectorySource(body, std::move(options)));
  for (std::string& f : ListFiles(directory, ".npz")) {
    const std::string stem = std::filesystem::path(f).filename().string();
    if (stem == "model.npz" || absl::StartsWith(stem, "shape")) continue;
    source->files_.push_back(std::move(f));
  }
  if (source->files_.empty()) {
    return absl::NotFoundError(absl::StrCat(directory, ": no AMASS .npz motion files"));
  }
  return source;
}

absl::StatusOr<MotionClip> AmassDirectorySource::Clip(int64_t index) const {
  if (index < 0 || index >= num_clips()) {
    return absl::OutOfRangeError(absl::StrCat("amass clip ", index, " of ", num_clips()));
  }
  return ReadAmassFile(files_[static_cast<size_t>(index)], body_, options_);
}

}  // namespace smd
