// `smd model defaults` as users run it: the real smd binary on a copy of the bundled model.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "absl/strings/str_cat.h"
#include "tests/testing/smd_command.h"
#include "tests/testing/temp_directory.h"

namespace smd {
namespace {

using testing::ReadAll;

// Runs `smd ARGS`; returns its exit code and sets *output to what it printed.
int RunSmd(const std::string& args, const std::string& dir, std::string* output) {
  const std::string log = dir + "/smd.log";
  const int status = testing::RunSmd(args, log);
  *output = ReadAll(log);
  return status;
}

TEST(SmdModelDefaults, SetsWhatLaterCallsUseAndKeepsTheWeights) {
  const std::string dir = testing::MakeTempDirectory("smd_model_defaults");
  const std::string original = std::string(SMD_SOURCE_DIR) + "/models/smd-default.smdmodel";
  const std::string model = dir + "/model.smdmodel";
  std::filesystem::copy_file(original, model);
  std::string out;

  ASSERT_EQ(RunSmd("model defaults --model " + model, dir, &out), 0) << out;
  EXPECT_NE(out.find("sampler ddim-"), std::string::npos) << out;

  ASSERT_EQ(RunSmd("model defaults --model " + model + " --steps 30 --guidance-dynamic 1.25", dir, &out), 0)
      << out;
  ASSERT_EQ(RunSmd("model defaults --model " + model, dir, &out), 0) << out;
  // The sampler kind and s_s were not given, so they are kept.
  EXPECT_NE(out.find("sampler ddim-30, guidance s_d 1.25"), std::string::npos) << out;

  // Out of range: refused, naming the option, and the bundle is left as it was.
  const std::string before = ReadAll(model);
  EXPECT_EQ(RunSmd("model defaults --model " + model + " --steps 5000", dir, &out), 1);
  EXPECT_NE(out.find("--steps 5000"), std::string::npos) << out;
  EXPECT_EQ(RunSmd("model defaults --model " + model + " --guidance-shape 1e9", dir, &out), 1);
  EXPECT_NE(out.find("--guidance"), std::string::npos) << out;
  EXPECT_EQ(ReadAll(model), before);

  // The same weights: with every setting given, both bundles generate the same motion.
  const std::string settings = " --text \"a person walks forward\" --frames 8 --seed 3 --sampler ddim --steps 3"
                               " --guidance-dynamic 0.85 --guidance-shape 0.7 --out ";
  ASSERT_EQ(RunSmd("generate --model " + original + settings + dir + "/a.npz", dir, &out), 0) << out;
  ASSERT_EQ(RunSmd("generate --model " + model + settings + dir + "/b.npz", dir, &out), 0) << out;
  const std::string a = ReadAll(dir + "/a.npz");
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, ReadAll(dir + "/b.npz"));
}

}  // namespace
}  // namespace smd
