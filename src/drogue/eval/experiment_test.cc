#include "drogue/eval/experiment.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "drogue/dataset/groundtruth.h"
#include "drogue/dataset/results.h"
#include "drogue/eval/plot.h"
#include "drogue/util/error.h"

namespace drogue {
namespace {

constexpr double kExactPx = 1e-12;  // figures recomputed from the same numbers

std::string TempDir(const std::string& name) {
  const std::string dir = (std::filesystem::temp_directory_path() / name).string();
  std::filesystem::remove_all(dir);
  return dir;
}

GroundTruthRow Row(int frame, double x_mm, double y_mm, cv::Point2d center_px) {
  GroundTruthRow row;
  row.frame = frame;
  row.center_px = center_px;
  row.center_in_left_mm = {x_mm, y_mm, 2000};
  row.axis_in_left = {0, 0, 1};
  return row;
}

FrameResult Result(int frame, const std::string& method, std::optional<cv::Point2d> center_px) {
  FrameResult r;
  r.frame = frame;
  r.method = method;
  r.ok = center_px.has_value();
  r.center_px = center_px;
  return r;
}

TEST(ErrorByDisplacement, BinsRadialErrorsByTheLargerLateralOffsetFromTheRigAxis) {
  const cv::Point2d axis_mm(50, 0);  // half a 100 mm baseline
  const std::vector<GroundTruthRow> truth = {
      Row(0, 50 + 30, 10, {100, 100}),    // d = 30 mm  -> bin 0
      Row(1, 50 - 20, -150, {200, 200}),  // d = 150 mm -> bin 1
      Row(2, 50 + 120, 40, {300, 300}),   // d = 120 mm -> bin 1
      Row(3, 50 + 250, 0, {400, 400}),    // d = 250 mm -> bin 2
  };
  const std::vector<FrameResult> results = {
      Result(0, "m", cv::Point2d(103, 104)),  // r = 5
      Result(1, "m", cv::Point2d(201, 200)),  // r = 1
      Result(1, "m", cv::Point2d(299, 299)),  // duplicate: ignored
      Result(2, "m", cv::Point2d(300, 307)),  // r = 7
      Result(3, "m", std::nullopt),           // lost: not in the errors
      Result(9, "m", cv::Point2d(0, 0)),      // no ground truth: ignored
      Result(0, "other", cv::Point2d(100, 100)),
  };
  const std::vector<MethodDisplacement> bins =
      ErrorByDisplacement(truth, results, {"m", "other"}, axis_mm);
  ASSERT_EQ(bins.size(), 2u);
  ASSERT_EQ(bins[0].bins.size(), 3u);
  EXPECT_EQ(bins[0].bins[0].frames, 1);
  EXPECT_NEAR(*bins[0].bins[0].rms_radial_px, 5, kExactPx);
  EXPECT_EQ(bins[0].bins[1].frames, 2);
  EXPECT_NEAR(*bins[0].bins[1].rms_radial_px, std::sqrt((1.0 + 49.0) / 2), kExactPx);
  EXPECT_EQ(bins[0].bins[2].frames, 0);
  EXPECT_FALSE(bins[0].bins[2].rms_radial_px);
  EXPECT_DOUBLE_EQ(bins[0].bins[2].low_mm, 200);
  EXPECT_DOUBLE_EQ(bins[0].bins[2].high_mm, 300);
  EXPECT_NEAR(*bins[1].bins[0].rms_radial_px, 0, kExactPx);
}

TEST(ExperimentOptions, RejectsUnknownOrRepeatedMethodsAndBadFramesPerGroup) {
  ExperimentOptions options;
  options.out_dir = "/tmp/unused";
  EXPECT_NO_THROW(options.Check());
  options.methods = {"box", "no-such-method"};
  EXPECT_THROW(options.Check(), InputError);
  options.methods = {"box", "box"};
  EXPECT_THROW(options.Check(), InputError);
  options.methods = {"box"};
  options.frames_per_group = 0;
  EXPECT_THROW(options.Check(), InputError);
  options.frames_per_group = kExperimentGroupSize + 1;
  EXPECT_THROW(options.Check(), InputError);
}

TEST(Experiment, SmokeRunWritesJsonWhoseFiguresAreEvaluateOfTheWrittenResults) {
  ExperimentOptions options;
  options.suite = "smoke";
  options.methods = {"box", "paper"};
  options.frames_per_group = 2;
  options.out_dir = TempDir("drogue_experiment_test");
  options.plots = false;
  const ExperimentResult result = RunExperiment(options);
  ASSERT_TRUE(result.success) << result.message;
  EXPECT_EQ(result.frames, 2);

  // Recompute from the files alone.
  const std::vector<GroundTruthRow> truth =
      ReadGroundTruth(options.out_dir + "/data/groundtruth.csv");
  ReadReport read_report;
  const std::vector<FrameResult> results =
      ReadResults(options.out_dir + "/results.jsonl", &read_report);
  EXPECT_EQ(results.size(), 4u);
  EXPECT_TRUE(read_report.malformed.empty());
  const EvalReport expected = Evaluate(truth, results, read_report);

  std::ifstream file(options.out_dir + "/experiment.json");
  ASSERT_TRUE(file.good());
  const nlohmann::json j = nlohmann::json::parse(file);
  for (const char* key : {"suite", "seed", "frames", "frames_per_group", "frame_ids", "methods",
                          "paper_reference", "timing_s", "plots", "notes"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["suite"], "smoke");
  ASSERT_EQ(j["methods"].size(), 2u);
  ASSERT_EQ(expected.methods.size(), 2u);
  for (std::size_t m = 0; m < 2; ++m) {
    const MethodMetrics& want = expected.methods[m];
    const nlohmann::json& got = j["methods"][m];
    EXPECT_EQ(got["method"], options.methods[m]);
    EXPECT_EQ(got["frames"], want.frames);
    EXPECT_EQ(got["lost"], want.lost);
    for (const char* key : {"displacement_bins", "timing_ms", "run_s", "median_radial_px"}) {
      EXPECT_TRUE(got.contains(key)) << key;
    }
    // A method that lost every frame has no errors (null): that is the pipeline's business,
    // not the experiment's; the figures must agree either way.
    if (want.rms_u_px) {
      EXPECT_NEAR(got["rms_u_px"].get<double>(), *want.rms_u_px, kExactPx);
      EXPECT_NEAR(got["rms_v_px"].get<double>(), *want.rms_v_px, kExactPx);
      EXPECT_NEAR(*result.report.methods[m].rms_v_px, *want.rms_v_px, kExactPx);
    } else {
      EXPECT_TRUE(got["rms_u_px"].is_null());
      EXPECT_EQ(want.lost, want.frames);
    }
  }
  // The box method never loses a frame with the ground-truth box.
  ASSERT_TRUE(expected.methods[0].rms_v_px);
  EXPECT_EQ(expected.methods[0].lost, 0);
  const std::string table = FormatTable1(result);
  EXPECT_NE(table.find("paper (published)"), std::string::npos);
  for (const MethodMetrics& m : expected.methods) {
    char row[96];
    std::snprintf(row, sizeof row, "%s", m.method.c_str());
    EXPECT_NE(table.find(row), std::string::npos) << table;
    if (!m.rms_v_px) continue;
    std::snprintf(row, sizeof row, "%.4f", *m.rms_v_px);
    EXPECT_NE(table.find(row), std::string::npos) << table;
    std::snprintf(row, sizeof row, "%.4f", *m.rms_u_px);
    EXPECT_NE(table.find(row), std::string::npos) << table;
  }
  EXPECT_NE(FormatDisplacementTable(result).find("box / paper"), std::string::npos);
}

TEST(DrawCenterOverlay, MarksTheGroundTruthAtItsEnlargedPixel) {
  const cv::Mat image(100, 100, CV_8UC1, cv::Scalar(0));
  const std::string path = TempDir("drogue_overlay_test.png");
  // Ground-truth pixel (50, 40) with crop (40, 30): crop pixel (10, 10), enlarged 4x: its
  // center is at (10.5 * 4, 10.5 * 4) = (42, 42).
  DrawCenterOverlay(path, image, cv::Rect(40, 30, 30, 30), 4, {50, 40}, {{"m", {55, 45}}});
  const cv::Mat drawn = cv::imread(path, cv::IMREAD_COLOR);
  ASSERT_EQ(drawn.size(), cv::Size(120, 120));
  const cv::Vec3b at = drawn.at<cv::Vec3b>(42, 42 + 6);  // on the cross's horizontal arm
  EXPECT_GT(at[0], 200);
  EXPECT_GT(at[1], 200);
  EXPECT_GT(at[2], 200);
  EXPECT_THROW(DrawCenterOverlay(path, image, cv::Rect(200, 200, 10, 10), 4, {0, 0}, {}),
               InputError);
}

}  // namespace
}  // namespace drogue
