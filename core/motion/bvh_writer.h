// Writing BVH: the inverse of ParseBvh (core/motion/bvh.h) for any BvhMotion, so that
// ParseBvh(FormatBvh(m)) reproduces m's hierarchy and values (to the 6 decimals written).
//
//   SMD_RETURN_IF_ERROR(WriteBvh(motion, "walk.bvh"));
#ifndef SMD_CORE_MOTION_BVH_WRITER_H_
#define SMD_CORE_MOTION_BVH_WRITER_H_

#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/motion/bvh.h"

namespace smd {

// The BVH text of `motion`: joints nested depth-first from the root (children in index
// order), End Sites for end_site joints, one MOTION line per frame with each joint's
// channels in that nesting order. INVALID_ARGUMENT if there is not exactly one root, a
// parent comes after its child, an End Site has channels or children, or `values` has
// the wrong number of columns or a non-finite value.
absl::StatusOr<std::string> FormatBvh(const BvhMotion& motion);

// FormatBvh, written atomically.
absl::Status WriteBvh(const BvhMotion& motion, const std::string& path);

}  // namespace smd

#endif  // SMD_CORE_MOTION_BVH_WRITER_H_
