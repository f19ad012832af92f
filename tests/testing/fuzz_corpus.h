// The inputs the fuzz targets (fuzz/) found problems with, kept in fuzz/corpus/<target>/ as
// regress-*: tests feed them to the parser and expect a clean Status.
//
//   std::string bytes = smd::testing::FuzzCorpusFile("obj", "regress-face-index-overflow.obj");
//
// Binary targets prefix their inputs with a mode byte; fuzz/fuzz_util.h's BinaryInput turns
// such a file into the bytes the parser saw.
#ifndef SMD_TESTS_TESTING_FUZZ_CORPUS_H_
#define SMD_TESTS_TESTING_FUZZ_CORPUS_H_

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace smd::testing {

// The bytes of fuzz/corpus/<target>/<name> under the source tree (SMD_SOURCE_DIR, from the
// environment or the build); empty if it cannot be read.
inline std::string FuzzCorpusFile(const std::string& target, const std::string& name) {
  const char* source = std::getenv("SMD_SOURCE_DIR");
  const std::string root = source != nullptr ? source : SMD_SOURCE_DIR;
  std::ifstream in(root + "/fuzz/corpus/" + target + "/" + name, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

}  // namespace smd::testing

#endif  // SMD_TESTS_TESTING_FUZZ_CORPUS_H_
