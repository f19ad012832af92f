// The procedural body, built once per resolution and shared by a test binary's suites.
//
//   const BodyModel& body = SharedProceduralBody(/*target_vertices=*/2000);  // small, fast
//
// Building takes a fraction of a second, but many tests need a body. A failed build is
// reported as a test failure and yields an empty model.
#ifndef SMD_TESTS_TESTING_PROCEDURAL_BODIES_H_
#define SMD_TESTS_TESTING_PROCEDURAL_BODIES_H_

#include <map>
#include <memory>
#include <mutex>

#include <gtest/gtest.h>

#include "core/body/procedural_body.h"

namespace smd::testing {

inline const BodyModel& SharedProceduralBody(int target_vertices = ProceduralBodyOptions{}.target_vertices) {
  static std::mutex mu;
  static auto* bodies = new std::map<int, std::unique_ptr<BodyModel>>;
  std::lock_guard<std::mutex> lock(mu);
  std::unique_ptr<BodyModel>& slot = (*bodies)[target_vertices];
  if (slot == nullptr) {
    absl::StatusOr<BodyModel> built = BuildProceduralBody({.target_vertices = target_vertices});
    EXPECT_TRUE(built.ok()) << built.status();
    slot = std::make_unique<BodyModel>(built.ok() ? *std::move(built) : BodyModel{});
  }
  return *slot;
}

}  // namespace smd::testing

#endif  // SMD_TESTS_TESTING_PROCEDURAL_BODIES_H_
