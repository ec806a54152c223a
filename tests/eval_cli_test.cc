// End-to-end: the built `drogue eval` on the fixture src/drogue/eval/testdata (groundtruth.csv,
// results.jsonl), whose figures are computed by hand below.
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "run_drogue.h"

namespace {

constexpr double kTolerance = 1e-9;
const std::string kData = DROGUE_EVAL_TESTDATA_DIR;

// Method "paper", frames 0..3 matched (line 5 duplicates frame 1, line 6 is frame 9 without
// ground truth, line 7 (NaN) and line 8 (no frame) are malformed, so frame 4 is missing):
//   errors (3,4), (0,0), (-1,0), frame 3 lost:
//   rms u = sqrt(10/3), rms v = sqrt(16/3), radial {5,0,1}: mean 2, median 1,
//   p95 = 1 + 0.9*(5-1) = 4.6, max 5;
//   center_mm on frames 0, 1 with errors (3,0,4), (0,0,0): rms 3d = sqrt(25/2), rms z = sqrt(8);
//   sigma 2, 1 on frames 0, 1: sqrt(mean(25/2, 0)) / sqrt((4+1)/2) = 2.5/sqrt(2.5) = sqrt(2.5);
//   no boxes: wrong box 0, 1, 2, never acquired; frame 9 is a false ok; the loss at 3 is never
//   reacquired (frame 4 has no result).
// Method "box", frames 0..4 (line 15, ok without center, and line 16 are malformed):
//   errors (2,0), (-2,0), (0,1), (0,-1), (0,0): rms u = sqrt(8/5), rms v = sqrt(2/5),
//   radial {2,2,1,1,0}: mean 1.2, median 1, p95 at position 3.8 between 2 and 2 = 2, max 2;
//   every box holds the true center: no wrong box, found at once (delay 0);
//   axis errors 0 and 10 deg on frames 0, 1: rms sqrt(50), 3 ok frames without an axis.
TEST(EvalCommand, PrintsHandComputedFiguresAsJson) {
  const CommandRun run =
      RunDrogue("eval " + kData + " --results " + kData + "/results.jsonl --json");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  EXPECT_EQ(j["ground_truth_frames"], 5);
  EXPECT_EQ(j["result_lines"], 15);
  ASSERT_EQ(j["malformed"].size(), 4u);
  EXPECT_EQ(j["malformed"][0]["line"], 7);
  EXPECT_EQ(j["malformed"][1]["line"], 8);
  EXPECT_EQ(j["malformed"][2]["line"], 15);
  EXPECT_EQ(j["malformed"][3]["line"], 16);
  EXPECT_NE(run.err.find("line 8: malformed"), std::string::npos) << run.err;
  ASSERT_EQ(j["methods"].size(), 2u);

  const nlohmann::json& paper = j["methods"][0];
  EXPECT_EQ(paper["method"], "paper");
  EXPECT_EQ(paper["frames"], 4);
  EXPECT_EQ(paper["ok"], 3);
  EXPECT_EQ(paper["lost"], 1);
  EXPECT_EQ(paper["missing_frames"], nlohmann::json({4}));
  EXPECT_EQ(paper["without_ground_truth_frames"], nlohmann::json({9}));
  EXPECT_EQ(paper["duplicate_frames"], nlohmann::json({1}));
  EXPECT_NEAR(paper["rms_u_px"].get<double>(), std::sqrt(10.0 / 3), kTolerance);
  EXPECT_NEAR(paper["rms_v_px"].get<double>(), std::sqrt(16.0 / 3), kTolerance);
  EXPECT_NEAR(paper["mean_radial_px"].get<double>(), 2, kTolerance);
  EXPECT_NEAR(paper["median_radial_px"].get<double>(), 1, kTolerance);
  EXPECT_NEAR(paper["p95_radial_px"].get<double>(), 4.6, kTolerance);
  EXPECT_NEAR(paper["max_radial_px"].get<double>(), 5, kTolerance);
  EXPECT_EQ(paper["frames_with_mm"], 2);
  EXPECT_NEAR(paper["rms_3d_mm"].get<double>(), std::sqrt(12.5), kTolerance);
  EXPECT_NEAR(paper["rms_z_mm"].get<double>(), std::sqrt(8.0), kTolerance);
  EXPECT_NEAR(paper["sigma_ratio"].get<double>(), std::sqrt(2.5), kTolerance);
  EXPECT_EQ(paper["wrong_box_frames"], nlohmann::json({0, 1, 2}));
  EXPECT_EQ(paper["false_ok_frames"], nlohmann::json({9}));
  EXPECT_EQ(paper["never_acquired"], 1);
  EXPECT_EQ(paper["loss_delays"], nlohmann::json::parse(R"([{"frame":3,"delay_frames":null}])"));
  EXPECT_TRUE(paper["rms_axis_deg"].is_null());

  const nlohmann::json& box = j["methods"][1];
  EXPECT_EQ(box["method"], "box");
  EXPECT_EQ(box["frames"], 5);
  EXPECT_EQ(box["lost"], 0);
  EXPECT_EQ(box["missing"], 0);
  EXPECT_NEAR(box["rms_u_px"].get<double>(), std::sqrt(8.0 / 5), kTolerance);
  EXPECT_NEAR(box["rms_v_px"].get<double>(), std::sqrt(2.0 / 5), kTolerance);
  EXPECT_NEAR(box["mean_radial_px"].get<double>(), 1.2, kTolerance);
  EXPECT_NEAR(box["median_radial_px"].get<double>(), 1, kTolerance);
  EXPECT_NEAR(box["p95_radial_px"].get<double>(), 2, kTolerance);
  EXPECT_TRUE(box["rms_3d_mm"].is_null());
  EXPECT_TRUE(box["sigma_ratio"].is_null());
  EXPECT_EQ(box["wrong_box"], 0);
  EXPECT_EQ(box["max_appearance_delay_frames"], 0);
  EXPECT_NEAR(box["rms_axis_deg"].get<double>(), std::sqrt(50.0), 1e-6);
  EXPECT_EQ(box["ok_without_axis"], 3);
}

// Another tool's minimal lines (frame, status, center_px): method named after the file.
// Errors against the fixture's truth (3,4), (0,0), (0,1), (0,-1), frame 2 lost:
// rms u = sqrt(9/4), rms v = sqrt(18/4).
TEST(EvalCommand, ScoresAnotherToolsMinimalLinesUnderTheFilesName) {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("theirs_" + std::to_string(getpid()) + ".jsonl"))
          .string();
  std::ofstream(path) << R"({"frame":0,"status":"ok","center_px":[643,364]})" << "\n"
                      << R"({"frame":1,"status":"ok","center_px":[650,360]})" << "\n"
                      << R"({"frame":2,"status":"lost"})" << "\n"
                      << R"({"frame":3,"status":"ok","center_px":[670,361]})" << "\n"
                      << R"({"frame":4,"status":"ok","center_px":[680,359]})" << "\n";
  const CommandRun run = RunDrogue("eval " + kData + " --results " + path + " --json");
  std::filesystem::remove(path);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.err, "");
  const nlohmann::json j = nlohmann::json::parse(run.out);
  EXPECT_TRUE(j["malformed"].empty());
  ASSERT_EQ(j["methods"].size(), 1u);
  const nlohmann::json& theirs = j["methods"][0];
  EXPECT_EQ(theirs["method"], "theirs_" + std::to_string(getpid()));
  EXPECT_EQ(theirs["ok"], 4);
  EXPECT_EQ(theirs["lost"], 1);
  EXPECT_NEAR(theirs["rms_u_px"].get<double>(), 1.5, kTolerance);
  EXPECT_NEAR(theirs["rms_v_px"].get<double>(), std::sqrt(4.5), kTolerance);
  EXPECT_TRUE(theirs["sigma_ratio"].is_null());
}

TEST(EvalCommand, PrintsAnAlignedTableByDefault) {
  const CommandRun run = RunDrogue("eval " + kData + " --results " + kData + "/results.jsonl");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("paper"), std::string::npos);
  EXPECT_NE(run.out.find("1.8257"), std::string::npos) << run.out;  // sqrt(10/3)
  EXPECT_NE(run.out.find("4 malformed"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("axis rms (deg)"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("7.0711"), std::string::npos) << run.out;  // sqrt(50)
  EXPECT_NE(run.err.find("results.jsonl: line 16: malformed"), std::string::npos) << run.err;
}

TEST(EvalCommand, ExitsWithTwoNamingAMissingFile) {
  const CommandRun no_truth =
      RunDrogue("eval " + kData + "/no_such_dir --results " + kData + "/results.jsonl");
  EXPECT_EQ(no_truth.exit_code, 2);
  EXPECT_NE(no_truth.err.find("no_such_dir/groundtruth.csv"), std::string::npos) << no_truth.err;
  const CommandRun no_results =
      RunDrogue("eval " + kData + " --results " + kData + "/missing.jsonl");
  EXPECT_EQ(no_results.exit_code, 2);
  EXPECT_NE(no_results.err.find("missing.jsonl"), std::string::npos) << no_results.err;
}

}  // namespace
