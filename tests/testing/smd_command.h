// Running the real smd binary from a test, as users run it, for the tests of the command
// line (tests/tools, whose target defines SMD_BINARY):
//
//   ASSERT_EQ(testing::RunSmd("data info " + dir, dir + "/info.log"), 0) << testing::ReadAll(dir + "/info.log");
#ifndef SMD_TESTS_TESTING_SMD_COMMAND_H_
#define SMD_TESTS_TESTING_SMD_COMMAND_H_

#include <cstdlib>
#include <string>

#include "absl/strings/str_cat.h"
#include "core/util/file_util.h"

namespace smd::testing {

// The file's text, or "" if it cannot be read (a failed command may not have written it).
inline std::string ReadAll(const std::string& path) { return ReadFileToString(path).value_or(""); }

// Runs `smd ARGS` with its standard output and error in `log`; its exit status, or -1 when
// it did not exit (a signal).
inline int RunSmd(const std::string& args, const std::string& log) {
  const int status = std::system(absl::StrCat(SMD_BINARY, " ", args, " > ", log, " 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace smd::testing

#endif  // SMD_TESTS_TESTING_SMD_COMMAND_H_
