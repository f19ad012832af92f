// Locating the open data in ../shared/data from tests.
//
//   TEST(MakeHuman, Loads) {
//     SMD_SHARED_FILE_OR_SKIP(path, "makehuman/3dobjs/base.obj");
//     ...
//   }
//
// The data lives beside the checkout (../shared/data), or where $SMD_SHARED_DATA points.
// In CI (CI=true) a missing file fails the test; elsewhere the test is skipped with a
// message saying what is missing.
#ifndef SMD_TESTS_TESTING_SHARED_DATA_H_
#define SMD_TESTS_TESTING_SHARED_DATA_H_

#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

namespace smd::testing {

inline std::string SharedDataDirectory() {
  if (const char* dir = std::getenv("SMD_SHARED_DATA"); dir != nullptr && *dir != '\0') return dir;
  const char* source = std::getenv("SMD_SOURCE_DIR");
  std::string root = source != nullptr ? source : SMD_SOURCE_DIR;
  return root + "/../shared/data";
}

inline bool InCi() {
  const char* ci = std::getenv("CI");
  return ci != nullptr && std::string(ci) == "true";
}

}  // namespace smd::testing

#define SMD_SHARED_FILE_OR_SKIP(var, relative)                                         \
  const std::string var = ::smd::testing::SharedDataDirectory() + "/" + (relative);   \
  if (!std::filesystem::exists(var)) {                                                 \
    if (::smd::testing::InCi()) FAIL() << "shared data file missing in CI: " << var;   \
    GTEST_SKIP() << "shared data file not found (skipping): " << var;                  \
  }

#endif  // SMD_TESTS_TESTING_SHARED_DATA_H_
