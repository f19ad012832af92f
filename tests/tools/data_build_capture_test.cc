// `smd data build --source procedural --bvh-dir ...` as users run it: the real smd binary
// mixes real CMU capture into the procedural motions, `smd data info` reports the mix, and
// the options a user can get wrong are refused with the option named.
//
// Four clips of ../shared/data/cmu-mocap/bvh-mb (linked into a folder of the same name, so
// that their performer ids, "bvh/02" and so on, and therefore their splits are the real
// ones): two of a training performer (02), one of a validation performer (06) and one of a
// held-out performer (01).
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "absl/strings/str_cat.h"
#include "tests/testing/shared_data.h"
#include "tests/testing/smd_command.h"
#include "tests/testing/temp_directory.h"

namespace smd {
namespace {

using testing::ReadAll;

// Runs `smd ARGS` with its output in DIR/NAME.log.
int RunSmd(const std::string& dir, const std::string& name, const std::string& args) {
  return testing::RunSmd(args, absl::StrCat(dir, "/", name, ".log"));
}

TEST(SmdDataBuild, MixesRealCaptureByPerformerAtTheWeightAndReportsIt) {
  SMD_SHARED_FILE_OR_SKIP(bvh_mb, "cmu-mocap/bvh-mb");
  const std::string source = SMD_SOURCE_DIR;
  const std::string dir = testing::MakeTempDirectory("smd_data_capture");
  const std::string clips = dir + "/bvh-mb";
  std::filesystem::create_directory(clips);
  for (const char* file : {"02_02.bvh", "02_03.bvh", "06_09.bvh", "01_14.bvh", "descriptions.tsv"}) {
    std::filesystem::create_symlink(bvh_mb + "/" + file, clips + "/" + file);
  }
  const std::string mapping = source + "/models/retarget/cmu_mb_to_smpl.json";
  const std::string common = absl::StrCat("data build --source procedural --subjects 30 --clips 40 --seed 2 --k 32 ",
                                          "--no-progress --bvh-dir ", clips);

  ASSERT_EQ(RunSmd(dir, "build", absl::StrCat(common, " --mapping ", mapping, " --capture-weight 0.25 --out ", dir,
                                              "/data")),
            0)
      << ReadAll(dir + "/build.log");
  const std::string built = ReadAll(dir + "/build.log");
  EXPECT_NE(built.find("capture: 4 real clips, weight 0.25"), std::string::npos) << built;

  const nlohmann::json manifest = nlohmann::json::parse(ReadAll(dir + "/data/manifest.json"));
  ASSERT_TRUE(manifest.contains("capture")) << manifest.dump();
  const nlohmann::json& capture = manifest["capture"];
  EXPECT_EQ(manifest["source"].get<std::string>(), "procedural+capture");
  EXPECT_EQ(capture["clips"].get<int>(), 4);
  EXPECT_DOUBLE_EQ(capture["weight"].get<double>(), 0.25);
  // Training bodies are whole subjects, so the weight is reached to within one window's
  // samples; here a few dozen training samples in all.
  EXPECT_NEAR(capture["train_fraction"].get<double>(), 0.25, 0.1) << capture.dump();
  // Each performer in exactly its own split: the held-out performer never trains.
  const nlohmann::json& performers = capture["performers"];
  EXPECT_EQ(performers["train"], nlohmann::json::array({"bvh/02"})) << performers.dump();
  EXPECT_EQ(performers["val"], nlohmann::json::array({"bvh/06"})) << performers.dump();
  EXPECT_EQ(performers["test"], nlohmann::json::array({"bvh/01"})) << performers.dump();
  for (const char* split : {"train", "val", "test"}) {
    EXPECT_GT(capture["windows"][split].get<int>(), 0) << split;
    EXPECT_GE(capture["samples"][split].get<int>(), capture["windows"][split].get<int>()) << split;
  }

  ASSERT_EQ(RunSmd(dir, "info", absl::StrCat("data info ", dir, "/data")), 0) << ReadAll(dir + "/info.log");
  const std::string info = ReadAll(dir + "/info.log");
  EXPECT_NE(info.find("capture: 4 real clips, weight 0.25"), std::string::npos) << info;
  EXPECT_NE(info.find("performers: bvh/01"), std::string::npos) << info;

  // What a user can get wrong: no mapping, a weight out of range. Nothing is written.
  EXPECT_NE(RunSmd(dir, "no-mapping", absl::StrCat(common, " --out ", dir, "/bad1")), 0);
  EXPECT_NE(ReadAll(dir + "/no-mapping.log").find("--bvh-dir needs --mapping"), std::string::npos)
      << ReadAll(dir + "/no-mapping.log");
  EXPECT_NE(RunSmd(dir, "weight", absl::StrCat(common, " --mapping ", mapping, " --capture-weight 1 --out ", dir,
                                               "/bad2")),
            0);
  EXPECT_NE(ReadAll(dir + "/weight.log").find("--capture-weight"), std::string::npos) << ReadAll(dir + "/weight.log");
  EXPECT_FALSE(std::filesystem::exists(dir + "/bad1/manifest.json"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/bad2/manifest.json"));
}

}  // namespace
}  // namespace smd
