// End-to-end: the built `drogue render` writes a dataset (smoke scenario on a small rig, and
// a scenario file) and rejects bad input with exit status 2.
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "drogue/camera/calibration_io.h"
#include "drogue/dataset/dataset.h"

#include "run_drogue.h"

namespace {

namespace fs = std::filesystem;

fs::path FreshDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("drogue_render_cli_test_" + name);
  fs::remove_all(dir);
  return dir;
}

// The paper's rig scaled down to 480x360, so the test renders fast.
std::string WriteSmallRig(const fs::path& path) {
  drogue::WriteStereoRig(drogue::SmallPaperRig(cv::Size(480, 360)), path.string());
  return path.string();
}

TEST(RenderCommand, WritesTheSmokeDatasetAndAJsonSummary) {
  const fs::path dir = FreshDir("smoke");
  fs::create_directories(dir);
  const std::string calib = WriteSmallRig(dir / "small.yaml");
  const CommandRun run = RunDrogue("render --scenario smoke --seed 3 --calib " + calib +
                                   " --out " + (dir / "out").string());
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json summary = nlohmann::json::parse(run.out);
  EXPECT_EQ(summary["frames"], 2);
  EXPECT_EQ(summary["seed"], 3);
  EXPECT_GT(summary["seconds_per_pair"].get<double>(), 0);
  const drogue::Dataset dataset = drogue::Dataset::Open((dir / "out").string());
  EXPECT_EQ(dataset.num_frames(), 2);
  EXPECT_EQ(dataset.rig().image_size, cv::Size(480, 360));
  EXPECT_EQ(dataset.ground_truth().size(), 2u);
  EXPECT_TRUE(dataset.Load(1).error.empty()) << dataset.Load(1).error;
}

TEST(RenderCommand, RendersAScenarioFile) {
  const fs::path dir = FreshDir("file");
  fs::create_directories(dir);
  WriteSmallRig(dir / "small.yaml");
  std::ofstream(dir / "two.yaml") << "%YAML:1.0\n---\ncalibration: small.yaml\nposes:\n"
                                     "  - { position_mm: [117, 0, 2000] }\n"
                                     "  - { position_mm: [117, 0, 2000], visible: 0 }\n";
  const CommandRun run =
      RunDrogue("render --scenario-file " + (dir / "two.yaml").string() + " --out " + (dir / "out").string());
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(nlohmann::json::parse(run.out)["frames"], 2);
  const drogue::Dataset dataset = drogue::Dataset::Open((dir / "out").string());
  EXPECT_EQ(dataset.ground_truth().size(), 1u);  // the negative has none
}

TEST(RenderCommand, BadInputExitsWithStatusTwo) {
  const fs::path dir = FreshDir("bad");
  const CommandRun unknown = RunDrogue("render --scenario no-such --out " + dir.string());
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.err.find("no-such"), std::string::npos) << unknown.err;
  const CommandRun unreadable = RunDrogue("render --scenario-file /nonexistent/s.yaml --out " + dir.string());
  EXPECT_EQ(unreadable.exit_code, 2);
  EXPECT_NE(unreadable.err.find("/nonexistent/s.yaml"), std::string::npos) << unreadable.err;
  const CommandRun unwritable = RunDrogue("render --scenario smoke --out /proc/drogue_cannot_write");
  EXPECT_EQ(unwritable.exit_code, 2);
  EXPECT_EQ(RunDrogue("render --out " + dir.string()).exit_code, 2);  // no scenario
}

}  // namespace
