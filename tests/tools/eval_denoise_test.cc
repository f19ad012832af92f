// `smd eval denoise` as users run it: the real smd binary on the bundled model and a small
// procedural dataset that `smd data build` writes for the test.
#include <cmath>
#include <cstdlib>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "absl/strings/str_cat.h"
#include "tests/testing/smd_command.h"
#include "tests/testing/temp_directory.h"

namespace smd {
namespace {

using testing::ReadAll;

// From nearly clean walks (t = 50 of 1000) any model that denoises keeps the crops' pace;
// every row (the swapped-root ones too) covers every reported noise level; an action the
// dataset lacks is refused.
TEST(SmdEvalDenoise, KeepsTheCropsPaceFromNearlyCleanDataAndNamesABadAction) {
  const std::string source = SMD_SOURCE_DIR;
  const std::string dir = testing::MakeTempDirectory("smd_eval_denoise");
  const std::string build = absl::StrCat(
      SMD_BINARY, " data build --source procedural --subjects 10 --clips 20 --seed 3 --no-progress --out ",
      dir, "/data > ", dir, "/data.log 2>&1");
  const int built = std::system(build.c_str());
  ASSERT_TRUE(WIFEXITED(built) && WEXITSTATUS(built) == 0) << ReadAll(dir + "/data.log");

  auto run = [&](const std::string& action, const std::string& out) {
    const std::string command = absl::StrCat(
        SMD_BINARY, " eval denoise --model ", source, "/models/smd-default.smdmodel --dataset ", dir,
        "/data --split train --action ", action, " --crops 4 --steps 10 --json ", dir, "/", out,
        ".json > ", dir, "/", out, ".log 2>&1");
    return std::system(command.c_str());
  };
  const int status = run("walk", "walk");
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << ReadAll(dir + "/walk.log");
  const nlohmann::json j = nlohmann::json::parse(ReadAll(dir + "/walk.json"));
  ASSERT_EQ(j["models"].size(), 1u);
  const nlohmann::json& m = j["models"][0];
  const double crops = m["crops_speed"].get<double>();
  EXPECT_GT(crops, 0.5) << "procedural walks travel";
  ASSERT_EQ(m["timesteps"].size(), 7u);
  ASSERT_EQ(m["noised_data_speed"].size(), 7u);
  ASSERT_EQ(m["sampler_path_speed"].size(), 7u);
  EXPECT_EQ(m["timesteps"][0].get<int>(), 1000);
  EXPECT_NEAR(m["noised_data_speed"][6].get<double>(), crops, 0.2 * crops) << m.dump();
  for (const char* row : {"sampler_path_speed", "path_with_noised_root_speed", "noised_with_path_root_speed"}) {
    ASSERT_EQ(m[row].size(), 7u) << row;
    for (const nlohmann::json& v : m[row]) EXPECT_TRUE(std::isfinite(v.get<double>())) << row;
  }
  EXPECT_NE(ReadAll(dir + "/walk.log").find("sampler path"), std::string::npos);

  const int bad = run("moonwalk", "bad");
  const std::string refusal = ReadAll(dir + "/bad.log");
  EXPECT_TRUE(WIFEXITED(bad) && WEXITSTATUS(bad) != 0) << refusal;
  EXPECT_NE(refusal.find("--action: the dataset " + dir + "/data has no action \"moonwalk\""),
            std::string::npos) << refusal;
}

}  // namespace
}  // namespace smd
