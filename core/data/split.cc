#include "core/data/split.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "core/data/mirror.h"

namespace smd {

absl::Status ValidateSplitRatios(const SplitRatios& r) {
  for (double v : {r.train, r.val, r.test}) {
    if (!(v >= 0.0 && v <= 1.0)) {
      return absl::InvalidArgumentError(absl::StrCat("split ratio ", v, " outside [0, 1]"));
    }
  }
  if (std::abs(r.train + r.val + r.test - 1.0) > 1e-6) {
    return absl::InvalidArgumentError(absl::StrCat("split ratios ", r.train, "/", r.val, "/",
                                                   r.test, " do not sum to 1"));
  }
  return absl::OkStatus();
}

uint64_t SubjectHash(absl::string_view id) {
  uint64_t h = 0xcbf29ce484222325ull;  // FNV-1a offset basis
  for (unsigned char c : id) {
    h ^= c;
    h *= 0x100000001b3ull;  // FNV prime
  }
  // splitmix64 finaliser: FNV's high bits barely change with the last byte.
  h ^= h >> 30;
  h *= 0xbf58476d1ce4e5b9ull;
  h ^= h >> 27;
  h *= 0x94d049bb133111ebull;
  h ^= h >> 31;
  return h;
}

Split AssignSplit(absl::string_view subject, const SplitRatios& ratios) {
  const std::string base = UnmirroredId(subject);
  // The top 53 bits as a double in [0, 1): exact, so the cut points are reproducible.
  const double u = static_cast<double>(SubjectHash(base) >> 11) * (1.0 / 9007199254740992.0);
  if (u < ratios.train) return Split::kTrain;
  if (u < ratios.train + ratios.val) return Split::kVal;
  return Split::kTest;
}

const char* SplitName(Split split) {
  switch (split) {
    case Split::kTrain: return "train";
    case Split::kVal: return "val";
    case Split::kTest: return "test";
  }
  return "train";
}

absl::StatusOr<Split> ParseSplit(absl::string_view name) {
  if (name == "train") return Split::kTrain;
  if (name == "val") return Split::kVal;
  if (name == "test") return Split::kTest;
  return absl::InvalidArgumentError(absl::StrCat("unknown split '", name, "'"));
}

}  // namespace smd
