// MotionSources over files: a directory of BVH clips retargeted onto a body
// (core/motion/bvh_retarget.h), and a directory tree of AMASS .npz files posed with an
// SMPL-family body (core/data/amass.h).
//
//   SMD_ASSIGN_OR_RETURN(auto bvh, BvhDirectorySource::Create(body, "cmu-mocap", mapping,
//                                                            "descriptions.tsv", {}));
//   SMD_ASSIGN_OR_RETURN(auto amass, AmassDirectorySource::Create(smpl, "AMASS", {}));
//
// Files are listed once at creation, sorted by path, so clip i is the same file on every
// run. Both are thread-safe: Clip only reads shared constant state.
#ifndef SMD_CORE_DATA_FILE_SOURCES_H_
#define SMD_CORE_DATA_FILE_SOURCES_H_

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/body/body_model.h"
#include "core/data/amass.h"
#include "core/data/motion_source.h"
#include "core/motion/bvh_retarget.h"
#include "core/motion/joint_mapping.h"

namespace smd {

// Every *.bvh under `directory` (recursively). Each clip is retargeted with the first of
// `mappings` that resolves against its skeleton (ChooseJointMapping), so one folder may
// mix skeletons (the CMU clips: Daz-style and ASF-style). Captions and actions from the
// descriptions TSV when one is given (ImportBvhFile). `body` must outlive the source.
class BvhDirectorySource : public MotionSource {
 public:
  // NOT_FOUND if the directory has no .bvh file or the descriptions file is missing;
  // INVALID_ARGUMENT for a malformed descriptions file.
  static absl::StatusOr<std::unique_ptr<BvhDirectorySource>> Create(
      const BodyModel& body, const std::string& directory, std::vector<JointMapping> mappings,
      const std::string& descriptions_path, RetargetOptions options);

  std::string name() const override { return "bvh"; }
  int64_t num_clips() const override { return static_cast<int64_t>(files_.size()); }
  absl::StatusOr<MotionClip> Clip(int64_t index) const override;

 private:
  BvhDirectorySource(const BodyModel& body, std::vector<JointMapping> mappings,
                     RetargetOptions options)
      : body_(body), mappings_(std::move(mappings)), options_(std::move(options)) {}

  // Constant after construction.
  const BodyModel& body_;
  const std::vector<JointMapping> mappings_;
  const RetargetOptions options_;
  std::vector<std::string> files_;
  std::map<std::string, std::string> descriptions_;
};

// Every *.npz under `directory` (recursively) except SMPL model files (named
// "model.npz" or starting with "shape"), read with ReadAmassFile. Clips keep their
// source's action and captions empty unless an annotation reader fills them later.
class AmassDirectorySource : public MotionSource {
 public:
  // NOT_FOUND if the directory has no .npz motion file.
  static absl::StatusOr<std::unique_ptr<AmassDirectorySource>> Create(
      const BodyModel& body, const std::string& directory, AmassOptions options);

  std::string name() const override { return "amass"; }
  int64_t num_clips() const override { return static_cast<int64_t>(files_.size()); }
  absl::StatusOr<MotionClip> Clip(int64_t index) const override;

 private:
  AmassDirectorySource(const BodyModel& body, AmassOptions options)
      : body_(body), options_(std::move(options)) {}

  const BodyModel& body_;
  const AmassOptions options_;
  std::vector<std::string> files_;
};

}  // namespace smd

#endif  // SMD_CORE_DATA_FILE_SOURCES_H_
