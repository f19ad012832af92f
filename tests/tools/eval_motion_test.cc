// `smd eval motion` as users run it: the real smd binary on the bundled model and
// evaluator, with few motions and few steps so that it runs in about a minute; its JSON
// read back and its HTML report opened in Chromium (web/test/eval-report-test.mjs).
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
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

TEST(SmdEvalMotion, ReportsEveryRowWithRealAsTheCeilingAndItsHtmlOpensInChromium) {
  const std::string source = SMD_SOURCE_DIR;
  const std::string dir = testing::MakeTempDirectory("smd_eval_motion");
  const std::string command = absl::StrCat(
      SMD_BINARY, " eval motion --model ", source, "/models/smd-default.smdmodel --evaluator ", source,
      "/models/smd-evaluator.smdeval --motions 32 --repeats 2 --mm-texts 2 --mm-generations 2",
      " --sampler ddim-2 --sampler ddim-4 --grid-dynamic 0.5,2.5 --grid-shape 0.7 --no-progress",
      " --json ", dir, "/eval.json --html ", dir, "/eval.html > ", dir, "/table.txt 2>&1");
  const int status = std::system(command.c_str());
  const std::string table = ReadAll(dir + "/table.txt");
  std::printf("%s\n", table.c_str());
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << table;
  EXPECT_NE(table.find("Real"), std::string::npos);

  const nlohmann::json j = nlohmann::json::parse(ReadAll(dir + "/eval.json"));
  // Real, ddim-2 and ddim-4 at the bundle's guidance (1.5 / 0.7), and the 2 x 1 grid at
  // ddim-2 (a grid point equal to the bundle's guidance would be scored once).
  ASSERT_EQ(j["rows"].size(), 5u) << j.dump(2);
  const nlohmann::json& real = j["rows"][0];
  EXPECT_TRUE(real["real"].get<bool>());
  for (const nlohmann::json& row : j["rows"]) {
    SCOPED_TRACE(row["label"].get<std::string>());
    EXPECT_GE(row["fid"]["mean"].get<double>(), 0);
    for (const nlohmann::json& top : row["r_precision"]) {
      EXPECT_GE(top["mean"].get<double>(), 0);
      EXPECT_LE(top["mean"].get<double>(), 1);
    }
    EXPECT_GT(row["diversity"]["mean"].get<double>(), 0);
    EXPECT_GT(row["joint_speed_m_per_s"]["max"].get<double>(), 0);
    if (!row["real"].get<bool>()) {
      // Two steps of DDIM are far from real motion: the evaluator must see it.
      EXPECT_GT(row["fid"]["mean"].get<double>(), real["fid"]["mean"].get<double>());
      EXPECT_TRUE(row.contains("multimodality"));
    }
  }
  // The evaluator recognises real motion's actions and retrieves its captions far above chance (3/32).
  EXPECT_GT(real["action_accuracy"]["mean"].get<double>(), 0.9);
  EXPECT_GT(real["r_precision"][2]["mean"].get<double>(), 0.5);

  const std::string web = source + "/web";
  const std::string chromium = "/usr/bin/chromium";
  for (const std::string& needed : {web + "/node_modules/playwright-core", chromium}) {
    if (std::filesystem::exists(needed)) continue;
    if (std::getenv("CI") != nullptr) FAIL() << needed << " is missing (scripts/install-deps.sh installs it)";
    GTEST_SKIP() << needed << " is missing (run scripts/install-deps.sh)";
  }
  const std::string browser = absl::StrCat("node ", web, "/test/eval-report-test.mjs ", dir, "/eval.html ", dir,
                                           " 5 ", chromium, " > ", dir, "/browser.json 2>&1");
  const int browser_status = std::system(browser.c_str());
  const std::string checks = ReadAll(dir + "/browser.json");
  std::printf("%s\nscreenshot in %s\n", checks.c_str(), dir.c_str());
  ASSERT_TRUE(WIFEXITED(browser_status)) << checks;
  EXPECT_EQ(WEXITSTATUS(browser_status), 0) << checks;
}

// --prompts: a user's prompts replace the test captions (fewer than 32: no R-precision), and a
// file without prompts is refused with its name.
TEST(SmdEvalMotion, ScoresAUsersPromptsAndNamesABadPromptsFile) {
  const std::string source = SMD_SOURCE_DIR;
  const std::string dir = testing::MakeTempDirectory("smd_eval_prompts");
  {
    std::ofstream(dir + "/prompts.txt") << "# mine\na person walks forward\n\na person jumps\na person waves\n";
    std::ofstream(dir + "/empty.txt") << "# nothing here\n\n";
    std::ofstream(dir + "/actions.tsv") << "walk\ta woman saunters forward\nrun\the bolts\nwave\ta man waves\n";
    std::ofstream(dir + "/bad-action.tsv") << "walk\ta woman saunters\nmoonwalk\the glides backwards\n";
  }
  auto run = [&](const std::string& prompts, const std::string& out, const std::string& more = "") {
    const std::string command = absl::StrCat(
        SMD_BINARY, " eval motion --model ", source, "/models/smd-default.smdmodel", more, " --evaluator ", source,
        "/models/smd-evaluator.smdeval --motions 32 --repeats 1 --mm-texts 1 --mm-generations 2 --sampler ddim-2",
        " --no-progress --prompts ", prompts, " --json ", dir, "/", out, ".json > ", dir, "/", out, ".log 2>&1");
    return std::system(command.c_str());
  };
  const int status = run(dir + "/prompts.txt", "prompts");
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << ReadAll(dir + "/prompts.log");
  const nlohmann::json j = nlohmann::json::parse(ReadAll(dir + "/prompts.json"));
  EXPECT_EQ(j["text_source"].get<std::string>(), dir + "/prompts.txt");
  ASSERT_EQ(j["rows"].size(), 2u);
  const nlohmann::json& generated = j["rows"][1];
  EXPECT_TRUE(generated["r_precision"][0].is_null()) << "3 prompts cannot fill a batch of 32";
  EXPECT_GT(generated["mm_dist"]["mean"].get<double>(), 0);
  EXPECT_GE(generated["fid"]["mean"].get<double>(), 0);

  const int bad = run(dir + "/empty.txt", "empty");
  const std::string message = ReadAll(dir + "/empty.log");
  EXPECT_TRUE(WIFEXITED(bad) && WEXITSTATUS(bad) != 0) << message;
  EXPECT_NE(message.find(dir + "/empty.txt: no prompts"), std::string::npos) << message;
  // Plain prompts name no action: no text accuracy.
  EXPECT_TRUE(generated["text_action_accuracy"].is_null());

  // ACTION<TAB>PROMPT: the classifier scores the motions against the prompts' actions.
  // Two models in one run (here the bundle and a copy of it under another name) are scored
  // on the same bodies, texts and seeds: the copy's row is the bundle's, to the digit.
  std::filesystem::copy_file(source + "/models/smd-default.smdmodel", dir + "/copy.smdmodel");
  const int scored = run(dir + "/actions.tsv", "actions", " --model " + dir + "/copy.smdmodel");
  ASSERT_TRUE(WIFEXITED(scored) && WEXITSTATUS(scored) == 0) << ReadAll(dir + "/actions.log");
  const nlohmann::json a = nlohmann::json::parse(ReadAll(dir + "/actions.json"));
  const double accuracy = a["rows"][1]["text_action_accuracy"]["mean"].get<double>();
  EXPECT_GE(accuracy, 0);
  EXPECT_LE(accuracy, 1);
  EXPECT_DOUBLE_EQ(a["rows"][0]["text_action_accuracy"]["mean"].get<double>(), 1.0);  // Real: its own clips
  EXPECT_NE(ReadAll(dir + "/actions.log").find("text acc."), std::string::npos);
  ASSERT_EQ(a["rows"].size(), 3u);
  EXPECT_EQ(a["rows"][1]["label"].get<std::string>().rfind("smd-default ddim-2", 0), 0u) << a["rows"][1]["label"];
  EXPECT_EQ(a["rows"][2]["label"].get<std::string>().rfind("copy ddim-2", 0), 0u) << a["rows"][2]["label"];
  EXPECT_EQ(a["rows"][2]["fid"]["mean"].get<double>(), a["rows"][1]["fid"]["mean"].get<double>());
  EXPECT_EQ(a["rows"][2]["text_action_accuracy"]["mean"].get<double>(), accuracy);

  const int unknown = run(dir + "/bad-action.tsv", "bad-action");
  const std::string refusal = ReadAll(dir + "/bad-action.log");
  EXPECT_TRUE(WIFEXITED(unknown) && WEXITSTATUS(unknown) != 0) << refusal;
  EXPECT_NE(refusal.find(dir + "/bad-action.tsv:2: \"moonwalk\" is not an action"), std::string::npos) << refusal;
}

// --bvh-dir: the CMU clips of held-out performers join the test set (and as many of the
// train performers' join Real's reference), so the report covers real captions too.
TEST(SmdEvalMotion, RealCaptureOfHeldOutPerformersJoinsTheTestSet) {
  SMD_SHARED_FILE_OR_SKIP(bvh_mb, "cmu-mocap/bvh-mb");
  const std::string source = SMD_SOURCE_DIR;
  const std::string dir = testing::MakeTempDirectory("smd_eval_capture");
  auto run = [&](const std::string& extra, const std::string& out) {
    const std::string command = absl::StrCat(
        SMD_BINARY, " eval motion --model ", source, "/models/smd-default.smdmodel --evaluator ", source,
        "/models/smd-evaluator.smdeval --motions 32 --repeats 1 --mm-texts 0 --sampler ddim-2 --no-progress", extra,
        " --json ", dir, "/", out, ".json > ", dir, "/", out, ".log 2>&1");
    const int status = std::system(command.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  };
  ASSERT_EQ(run("", "procedural"), 0) << ReadAll(dir + "/procedural.log");
  ASSERT_EQ(run(absl::StrCat(" --bvh-dir ", bvh_mb, " --mapping ", source, "/models/retarget/cmu_mb_to_smpl.json"),
                "capture"),
            0)
      << ReadAll(dir + "/capture.log");
  const nlohmann::json procedural = nlohmann::json::parse(ReadAll(dir + "/procedural.json"));
  const nlohmann::json capture = nlohmann::json::parse(ReadAll(dir + "/capture.json"));
  const int real_clips = capture["capture_test_clips"].get<int>();
  EXPECT_GT(real_clips, 0);
  EXPECT_EQ(procedural["capture_test_clips"].get<int>(), 0);
  EXPECT_EQ(capture["test_clips"].get<int>(), procedural["test_clips"].get<int>() + real_clips);
  EXPECT_GT(capture["train_clips"].get<int>(), procedural["train_clips"].get<int>());
  EXPECT_NE(ReadAll(dir + "/capture.log").find(absl::StrCat(real_clips, " of them real capture")), std::string::npos);
  // Other performers' movements: Real's FID against the train split moves.
  EXPECT_NE(capture["rows"][0]["fid"]["mean"].get<double>(), procedural["rows"][0]["fid"]["mean"].get<double>());

  EXPECT_NE(run(" --bvh-dir " + bvh_mb, "unmapped"), 0);
  EXPECT_NE(ReadAll(dir + "/unmapped.log").find("--bvh-dir needs --mapping"), std::string::npos)
      << ReadAll(dir + "/unmapped.log");
}

}  // namespace
}  // namespace smd
