#include "core/data/mirror.h"

#include <cctype>
#include <utility>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "core/util/status_macros.h"

namespace smd {
namespace {

absl::Status CheckPermutation(const std::vector<int>& map, Eigen::Index size,
                              absl::string_view what) {
  if (static_cast<Eigen::Index>(map.size()) != size) {
    return absl::InvalidArgumentError(absl::StrCat("mirror: ", what, " map has ", map.size(),
                                                   " entries, expected ", size,
                                                   map.empty() ? " (the body has no mirror map)"
                                                               : ""));
  }
  std::vector<bool> seen(map.size(), false);
  for (int m : map) {
    if (m < 0 || m >= size || seen[m]) {
      return absl::InvalidArgumentError(
          absl::StrCat("mirror: ", what, " map is not a permutation (entry ", m, ")"));
    }
    seen[m] = true;
  }
  return absl::OkStatus();
}

// Lower-case word pairs swapped by MirrorCaption (both directions are listed).
constexpr std::pair<const char*, const char*> kWordPairs[] = {
    {"left", "right"},
    {"leftward", "rightward"},
    {"leftwards", "rightwards"},
    {"clockwise", "counterclockwise"},
};

std::string SwapWord(const std::string& word) {
  std::string lower = word;
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  const char* swapped = nullptr;
  for (const auto& [a, b] : kWordPairs) {
    if (lower == a) {
      swapped = b;
      break;
    }
    if (lower == b) {
      swapped = a;
      break;
    }
  }
  if (swapped == nullptr) return word;
  std::string out = swapped;
  if (!word.empty() && std::isupper(static_cast<unsigned char>(word[0]))) {
    out[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(out[0])));
  }
  return out;
}

}  // namespace

absl::StatusOr<FrameBatch> MirrorFrames(const FrameBatch& frames, const std::vector<int>& mirror) {
  if (frames.cols() % 3 != 0) {
    return absl::InvalidArgumentError("mirror: frames must be [F, N * 3]");
  }
  const Eigen::Index n = frames.cols() / 3;
  SMD_RETURN_IF_ERROR(CheckPermutation(mirror, n, "vertex"));
  FrameBatch out(frames.rows(), frames.cols());
  for (Eigen::Index f = 0; f < frames.rows(); ++f) {
    const float* in = frames.row(f).data();
    float* o = out.row(f).data();
    for (Eigen::Index v = 0; v < n; ++v) {
      const float* src = in + 3 * Eigen::Index{mirror[v]};
      o[3 * v] = -src[0];
      o[3 * v + 1] = src[1];
      o[3 * v + 2] = src[2];
    }
  }
  return out;
}

absl::StatusOr<RowMatrixXf> MirrorJointRotations(const RowMatrixXf& rotations,
                                                 const std::vector<int>& joint_mirror) {
  if (rotations.cols() % 3 != 0) {
    return absl::InvalidArgumentError("mirror: rotations must be [F, 3 J]");
  }
  const Eigen::Index j = rotations.cols() / 3;
  SMD_RETURN_IF_ERROR(CheckPermutation(joint_mirror, j, "joint"));
  RowMatrixXf out(rotations.rows(), rotations.cols());
  for (Eigen::Index f = 0; f < rotations.rows(); ++f) {
    for (Eigen::Index i = 0; i < j; ++i) {
      const Eigen::Index src = 3 * Eigen::Index{joint_mirror[i]};
      out(f, 3 * i) = rotations(f, src);
      out(f, 3 * i + 1) = -rotations(f, src + 1);
      out(f, 3 * i + 2) = -rotations(f, src + 2);
    }
  }
  return out;
}

RowMatrixXf MirrorTranslations(const RowMatrixXf& translations) {
  RowMatrixXf out = translations;
  out.col(0) = -translations.col(0);
  return out;
}

RowMatrixXf MirrorAxisAngles(const RowMatrixXf& axis_angles) {
  RowMatrixXf out = axis_angles;
  out.col(1) = -axis_angles.col(1);
  out.col(2) = -axis_angles.col(2);
  return out;
}

absl::StatusOr<PosedClip> MirrorPosedClip(const PosedClip& posed,
                                          const std::vector<int>& vertex_mirror) {
  PosedClip out;
  SMD_ASSIGN_OR_RETURN(out.vertices, MirrorFrames(posed.vertices, vertex_mirror));
  out.root_position = MirrorTranslations(posed.root_position);
  out.root_rotation = MirrorAxisAngles(posed.root_rotation);
  return out;
}

absl::StatusOr<MotionClip> MirrorMotionClip(const MotionClip& clip,
                                            const std::vector<int>& joint_mirror,
                                            const Eigen::Vector3f& root_rest) {
  MotionClip out = clip;
  SMD_ASSIGN_OR_RETURN(out.joint_rotations, MirrorJointRotations(clip.joint_rotations, joint_mirror));
  out.root_translation = clip.root_translation;
  if (root_rest.x() == 0.0f) {
    out.root_translation.col(0) = -clip.root_translation.col(0);
  } else {
    // Reflect where the pelvis is, then take the rest offset off again.
    out.root_translation.col(0) =
        (-(clip.root_translation.col(0).array() + root_rest.x()) - root_rest.x()).matrix();
  }
  out.id = MirrorId(clip.id);
  out.subject = MirrorId(clip.subject);
  for (std::string& caption : out.captions) caption = MirrorCaption(caption);
  return out;
}

std::string MirrorCaption(absl::string_view caption) {
  std::string out;
  out.reserve(caption.size() + 8);
  size_t i = 0;
  while (i < caption.size()) {
    if (std::isalpha(static_cast<unsigned char>(caption[i]))) {
      size_t end = i;
      while (end < caption.size() && std::isalpha(static_cast<unsigned char>(caption[end]))) ++end;
      out += SwapWord(std::string(caption.substr(i, end - i)));
      i = end;
    } else {
      out += caption[i++];
    }
  }
  return out;
}

std::string MirrorId(absl::string_view id) {
  if (absl::EndsWith(id, kMirrorSuffix)) return UnmirroredId(id);
  return absl::StrCat(id, kMirrorSuffix);
}

std::string UnmirroredId(absl::string_view id) {
  if (absl::EndsWith(id, kMirrorSuffix)) {
    return std::string(id.substr(0, id.size() - (sizeof kMirrorSuffix - 1)));
  }
  return std::string(id);
}

}  // namespace smd
