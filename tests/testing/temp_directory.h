// A fresh directory of the test process's own under the system's temporary directory:
// test binaries run in parallel under CTest, so fixed /tmp paths would collide.
//
//   const std::string dir = testing::MakeTempDirectory("smd_export");
#ifndef SMD_TESTS_TESTING_TEMP_DIRECTORY_H_
#define SMD_TESTS_TESTING_TEMP_DIRECTORY_H_

#include <stdlib.h>

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

namespace smd::testing {

// "<tmp>/<prefix>_XXXXXX", created (mkdtemp); a test failure if it cannot be.
inline std::string MakeTempDirectory(const std::string& prefix) {
  std::string pattern = (std::filesystem::temp_directory_path() / (prefix + "_XXXXXX")).string();
  EXPECT_NE(mkdtemp(pattern.data()), nullptr) << pattern;
  return pattern;
}

}  // namespace smd::testing

#endif  // SMD_TESTS_TESTING_TEMP_DIRECTORY_H_
