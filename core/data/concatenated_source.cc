#include "core/data/concatenated_source.h"

#include <algorithm>

#include "absl/strings/str_cat.h"

namespace smd {

ConcatenatedMotionSource::ConcatenatedMotionSource(std::string name,
                                                   std::vector<const MotionSource*> parts)
    : name_(std::move(name)), parts_(std::move(parts)) {
  for (const MotionSource* part : parts_) {
    first_.push_back(total_);
    total_ += part->num_clips();
  }
}

absl::StatusOr<MotionClip> ConcatenatedMotionSource::Clip(int64_t index) const {
  if (index < 0 || index >= total_) {
    return absl::OutOfRangeError(absl::StrCat(name_, " clip ", index, " of ", total_));
  }
  // The last part starting at or before `index`: first_[p] <= index < first_[p + 1], so
  // it is never one without clips.
  const size_t p = static_cast<size_t>(std::upper_bound(first_.begin(), first_.end(), index) -
                                       first_.begin()) - 1;
  return parts_[p]->Clip(index - first_[p]);
}

std::vector<std::string> ConcatenatedMotionSource::ActionNames() const {
  std::vector<std::string> names;
  for (const MotionSource* part : parts_) {
    for (std::string& name : part->ActionNames()) {
      if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(std::move(name));
    }
  }
  return names;
}

}  // namespace smd
