// Deterministic train/val/test assignment by subject: a subject's split is a function of
// its id alone (a stable hash mapped to [0, 1) and cut at the ratios), so the split is the
// same on every run and machine, adding subjects never moves existing ones, and no
// subject's clips are in two splits. Mirrored subjects ("s012~m") share their original's
// split, so a body never leaks into val/test through its mirror image.
//
//   Split s = AssignSplit("procedural/s0042", SplitRatios{});   // e.g. Split::kTrain
//   SplitName(s)                                               // "train"
#ifndef SMD_CORE_DATA_SPLIT_H_
#define SMD_CORE_DATA_SPLIT_H_

#include <cstdint>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace smd {

enum class Split { kTrain = 0, kVal = 1, kTest = 2 };
inline constexpr int kNumSplits = 3;

struct SplitRatios {
  double train = 0.8;
  double val = 0.1;
  double test = 0.1;
};

// OK if every ratio is in [0, 1] and they sum to 1 within 1e-6; INVALID_ARGUMENT otherwise.
absl::Status ValidateSplitRatios(const SplitRatios& ratios);

// A stable 64-bit hash of `id` (FNV-1a, then a splitmix64 finaliser so that ids differing
// in one trailing digit spread over [0, 2^64)). The same on every platform.
uint64_t SubjectHash(absl::string_view id);

// The split of `subject` (its mirror suffix ignored). REQUIRES: ValidateSplitRatios(ratios).
Split AssignSplit(absl::string_view subject, const SplitRatios& ratios);

// "train", "val", "test".
const char* SplitName(Split split);

// Inverse of SplitName; INVALID_ARGUMENT for another name.
absl::StatusOr<Split> ParseSplit(absl::string_view name);

}  // namespace smd

#endif  // SMD_CORE_DATA_SPLIT_H_
