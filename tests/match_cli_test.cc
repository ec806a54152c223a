// End-to-end: the built `drogue match` on OpenCV's Middlebury "Aloe" sample pair (package
// opencv-doc) and on a missing file.
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "run_drogue.h"

namespace {

TEST(MatchCommand, PrintsRectifiedAloeMatchesAsJsonLines) {
  const std::filesystem::path dir = DROGUE_OPENCV_SAMPLES_DIR;
  const std::filesystem::path left = dir / "aloeL.jpg", right = dir / "aloeR.jpg";
  ASSERT_TRUE(std::filesystem::exists(left) && std::filesystem::exists(right))
      << "aloeL.jpg/aloeR.jpg missing in " << dir << " (package opencv-doc)";
  const CommandRun run =
      RunDrogue("match " + left.string() + " " + right.string() + " --rectified");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.err.find("GMS inliers"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("sub-pixel refined"), std::string::npos) << run.err;
  std::istringstream lines(run.out);
  int count = 0;
  for (std::string line; std::getline(lines, line); ++count) {
    const nlohmann::json match = nlohmann::json::parse(line);
    EXPECT_DOUBLE_EQ(match.at("y2").get<double>(), match.at("y1").get<double>());
    EXPECT_GT(match.at("x1").get<double>(), match.at("x2").get<double>());
  }
  EXPECT_GE(count, 1000);
}

TEST(MatchCommand, NamesAnUnreadableImageAndExitsWithTwo) {
  const CommandRun run = RunDrogue("match /nonexistent/left.png /nonexistent/right.png");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("/nonexistent/left.png"), std::string::npos) << run.err;
  EXPECT_TRUE(run.out.empty());
}

}  // namespace
