// The web viewer (web/index.html) in a real headless browser: a motion the bundled model
// generated is exported to .glb, and web/test/viewer-test.mjs opens it in Debian's
// chromium through playwright-core, shows two instants and checks the screenshots (the
// body visible in both, moved between them). Required in CI; skipped elsewhere when
// chromium or web/node_modules is missing.
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "absl/strings/str_cat.h"
#include "core/export/motion_gltf.h"
#include "tests/testing/bundled_walk.h"
#include "tests/testing/temp_directory.h"

namespace smd {
namespace {

TEST(WebViewer, PlaysAGeneratedGlbInChromium) {
  const std::string web = std::string(SMD_SOURCE_DIR) + "/web";
  const std::string chromium = "/usr/bin/chromium";
  for (const std::string& needed : {web + "/node_modules/three", web + "/node_modules/playwright-core", chromium}) {
    if (std::filesystem::exists(needed)) continue;
    if (std::getenv("CI") != nullptr) FAIL() << needed << " is missing (scripts/install-deps.sh installs it)";
    GTEST_SKIP() << needed << " is missing (run scripts/install-deps.sh)";
  }
  const std::string dir = testing::MakeTempDirectory("smd_web");
  testing::WalkSpec spec;
  spec.seed = 11;
  spec.shape_seed = 5;
  absl::StatusOr<MeshMotion> motion = testing::BundledWalk(spec);
  ASSERT_TRUE(motion.ok()) << motion.status();
  const std::string glb = dir + "/walk.glb";
  ASSERT_TRUE(WriteMotionGlb(*motion, glb).ok());

  const std::string report = dir + "/report.json";
  const std::string command = absl::StrCat("node ", web, "/test/viewer-test.mjs ", glb, " ", dir, " ", chromium,
                                           " > ", report, " 2>&1");
  const int status = std::system(command.c_str());
  std::ifstream in(report);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::printf("%s\nscreenshots in %s\n", text.c_str(), dir.c_str());
  ASSERT_TRUE(WIFEXITED(status)) << text;
  EXPECT_EQ(WEXITSTATUS(status), 0) << text;
  EXPECT_TRUE(std::filesystem::exists(dir + "/viewer-start.png"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/viewer-middle.png"));
}

}  // namespace
}  // namespace smd
