#include "drogue/eval/experiment.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "drogue/dataset/dataset.h"
#include "drogue/dataset/groundtruth.h"
#include "drogue/dataset/results.h"
#include "drogue/eval/experiment_figures.h"
#include "drogue/eval/plot.h"
#include "drogue/eval/test_results.h"
#include "drogue/sim/scenario_library.h"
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

TEST(ErrorByDisplacement, BinsRadialErrorsByTheLargerLateralOffsetFromTheRigAxis) {
  const cv::Point2d axis_mm(50, 0);  // half a 100 mm baseline
  const std::vector<GroundTruthRow> truth = {
      Row(0, 50 + 30, 10, {100, 100}),    // d = 30 mm  -> bin 0
      Row(1, 50 - 20, -150, {200, 200}),  // d = 150 mm -> bin 1
      Row(2, 50 + 120, 40, {300, 300}),   // d = 120 mm -> bin 1
      Row(3, 50 + 250, 0, {400, 400}),    // d = 250 mm -> bin 2
  };
  const std::vector<FrameResult> results = {
      TestResult(0, "m", cv::Point2d(103, 104)),  // r = 5
      TestResult(1, "m", cv::Point2d(201, 200)),  // r = 1
      TestResult(1, "m", cv::Point2d(299, 299)),  // duplicate: ignored
      TestResult(2, "m", cv::Point2d(300, 307)),  // r = 7
      TestResult(3, "m", std::nullopt),           // lost: not in the errors
      TestResult(9, "m", cv::Point2d(0, 0)),      // no ground truth: ignored
      TestResult(0, "other", cv::Point2d(100, 100)),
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

TEST(ExperimentJson, HoldsTheOptionsAndEveryMethodsFiguresInMethodOrder) {
  ExperimentOptions options;
  options.suite = "s";
  options.seed = 7;
  options.frames_per_group = 2;
  options.methods = {"a", "b"};
  options.box_from_groundtruth = true;
  ExperimentResult result;
  result.frames = 2;
  result.frame_ids = {3, 8};
  result.report.ground_truth_frames = 2;
  result.report.result_lines = 3;
  MethodMetrics a;
  a.method = "a";
  a.frames = 2;
  a.rms_v_px = 0.5;
  result.report.methods = {a};  // "b" wrote no results
  const std::vector<DisplacementBin> bins = {{0, 100, 1, 0.25}, {100, 200, 0, std::nullopt}};
  result.displacement = {{"a", bins}, {"b", bins}};
  result.stage_one = {{"a", 2, 1, 2}, {"b", 0, 0, 0}};
  result.timing = {{"a", 1.5, {{"detect", {3, 4}}}}, {"b", 0.5, {}}};
  result.plots = {"p.png"};
  result.notes = {"n"};
  result.render_s = 1;
  result.run_s = 2;
  result.total_s = 3;

  const nlohmann::json j = ToJson(options, result);
  EXPECT_EQ(j["suite"], "s");
  EXPECT_EQ(j["seed"], 7);
  EXPECT_EQ(j["frames_per_group"], 2);
  EXPECT_EQ(j["box_from_groundtruth"], true);
  EXPECT_EQ(j["frames"], 2);
  EXPECT_EQ(j["frame_ids"], nlohmann::json({3, 8}));
  EXPECT_EQ(j["ground_truth_frames"], 2);
  EXPECT_EQ(j["result_lines"], 3);
  EXPECT_DOUBLE_EQ(j["paper_reference"]["rms_v_px"].get<double>(), kPaperRmsVerticalPx);
  ASSERT_EQ(j["methods"].size(), 2u);
  const nlohmann::json& first = j["methods"][0];
  EXPECT_EQ(first["method"], "a");
  EXPECT_EQ(first["frames"], 2);
  EXPECT_DOUBLE_EQ(first["rms_v_px"].get<double>(), 0.5);
  EXPECT_TRUE(first["rms_u_px"].is_null());
  ASSERT_EQ(first["displacement_bins"].size(), 2u);
  EXPECT_DOUBLE_EQ(first["displacement_bins"][0]["rms_radial_px"].get<double>(), 0.25);
  EXPECT_EQ(first["displacement_bins"][0]["frames"], 1);
  EXPECT_DOUBLE_EQ(first["displacement_bins"][1]["low_mm"].get<double>(), 100);
  EXPECT_TRUE(first["displacement_bins"][1]["rms_radial_px"].is_null());
  EXPECT_DOUBLE_EQ(first["run_s"].get<double>(), 1.5);
  EXPECT_EQ(first["detector_runs"], 2);
  EXPECT_EQ(first["roi_covers_drogue"], nlohmann::json({{"covered", 1}, {"frames", 2}}));
  EXPECT_DOUBLE_EQ(first["timing_ms"]["detect"]["median"].get<double>(), 3);
  EXPECT_DOUBLE_EQ(first["timing_ms"]["detect"]["p95"].get<double>(), 4);
  const nlohmann::json& second = j["methods"][1];
  EXPECT_EQ(second["method"], "b");
  EXPECT_FALSE(second.contains("frames"));  // no results: no EvalReport entry
  EXPECT_FALSE(second.contains("timing_ms"));
  EXPECT_DOUBLE_EQ(second["run_s"].get<double>(), 0.5);
  EXPECT_EQ(second["displacement_bins"].size(), 2u);
  EXPECT_EQ(j["timing_s"], nlohmann::json({{"render", 1.0}, {"run", 2.0}, {"total", 3.0}}));
  EXPECT_EQ(j["plots"], nlohmann::json({"p.png"}));
  EXPECT_EQ(j["notes"], nlohmann::json({"n"}));
}

TEST(ExperimentFigures, OverlaysTheFrameOfLargestDisplacementZoomedToItsLargestError) {
  const std::string out = TempDir("drogue_experiment_figures_test");
  const Scenario scenario = MakeNamedScenario("smoke", 1, SmallPaperRig({320, 240}));
  {
    DatasetWriter writer(out + "/data", scenario.rig);
    for (int i = 0; i < static_cast<int>(scenario.frames.size()); ++i) {
      const StereoFrame frame = RenderScenarioFrame(scenario, i);
      writer.Add(i, frame.left, frame.right, frame.ground_truth);
    }
    writer.Finish();
  }
  const Dataset dataset = Dataset::Open(out + "/data");
  const std::vector<GroundTruthRow>& truth = dataset.ground_truth();
  ASSERT_EQ(truth.size(), 2u);
  const cv::Vec3d axis = dataset.rig().RightCenterInLeftMm() / 2;
  const cv::Point2d axis_mm(axis[0], axis[1]);
  // smoke's second frame is the farther from the rig axis (120 mm against 80 mm).
  ASSERT_GT(LateralDisplacementMm(truth[1], axis_mm), LateralDisplacementMm(truth[0], axis_mm));
  // Frame 1's largest error is 10 px: a zoom of half-width ceil(1.5 * 10) = 15 px, 31 px
  // wide, enlarged 640 / 31 = 20 times. Frame 0's 2 px error would give 13 px, 49 times.
  const std::vector<FrameResult> results = {
      TestResult(0, "m", truth[0].center_px + cv::Point2d(2, 0)),
      TestResult(1, "m", truth[1].center_px + cv::Point2d(6, 8)),
      TestResult(1, "lost", std::nullopt),
  };
  ExperimentOptions options;
  options.methods = {"m", "lost"};
  options.out_dir = out;
  std::vector<std::string> notes;
  const std::vector<std::string> plots = WriteExperimentFigures(
      options, dataset, results,
      ErrorByDisplacement(truth, results, options.methods, axis_mm), axis_mm, notes);
  EXPECT_EQ(notes.empty(), GnuplotAvailable());
  ASSERT_GE(plots.size(), 3u);
  EXPECT_EQ(plots[plots.size() - 2], out + "/center_overlay_drogue.png");
  EXPECT_EQ(plots.back(), out + "/center_overlay.png");
  for (const std::string& path : plots) EXPECT_TRUE(std::filesystem::exists(path)) << path;
  const cv::Mat zoom = cv::imread(out + "/center_overlay.png", cv::IMREAD_COLOR);
  EXPECT_EQ(zoom.size(), cv::Size(31 * 20, 31 * 20));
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
