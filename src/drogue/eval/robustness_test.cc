#include "drogue/eval/robustness.h"

#include <cmath>

#include <gtest/gtest.h>

#include "drogue/eval/test_results.h"
#include "drogue/util/error.h"

namespace drogue {
namespace {

constexpr double kExactPx = 1e-12;  // figures recomputed from the same numbers

GroundTruthRow Row(int frame, cv::Point2d center_px) {
  GroundTruthRow row;
  row.frame = frame;
  row.center_px = center_px;
  return row;
}

TEST(BreakdownByLevel, CountsLostAndWrongFramesAndTheRmsOfEachLevel) {
  // Levels of kSweepFramesPerLevel frame ids each: 0-9, 10-19, 20-29.
  const std::vector<double> levels = {95, 30, 5};
  const std::vector<GroundTruthRow> truth = {Row(0, {100, 100}), Row(1, {200, 200}),
                                             Row(2, {300, 300}), Row(10, {100, 100}),
                                             Row(11, {200, 200}), Row(20, {300, 300}),
                                             Row(35, {0, 0})};  // beyond the levels
  const std::vector<FrameResult> results = {
      TestResult(0, "m", cv::Point2d(103, 104)),      // 5 px: ok and wrong
      TestResult(1, "m", cv::Point2d(201, 200)),      // 1 px
      TestResult(1, "m", cv::Point2d(250, 250)),      // duplicate: ignored
      TestResult(2, "m", std::nullopt),               // lost
      TestResult(10, "m", cv::Point2d(100, 100.5)),   // 0.5 px; frame 11 has no result: lost
      TestResult(20, "m", std::nullopt),              // lost
      TestResult(5, "m", cv::Point2d(0, 0)),          // no ground truth: ignored
      TestResult(35, "m", cv::Point2d(9, 9)),         // beyond the levels: ignored
      TestResult(0, "other", cv::Point2d(100, 102)),  // exactly kWrongCenterPx: not wrong
  };
  const std::vector<MethodCurve> curves = BreakdownByLevel(truth, results, {"m", "other"}, levels);
  ASSERT_EQ(curves.size(), 2u);
  ASSERT_EQ(curves[0].levels.size(), 3u);
  const LevelFigures& first = curves[0].levels[0];
  EXPECT_EQ(first.level, 95);
  EXPECT_EQ(first.frames, 3);
  EXPECT_EQ(first.ok, 2);
  EXPECT_EQ(first.lost, 1);
  EXPECT_EQ(first.wrong, 1);
  EXPECT_NEAR(first.lost_percent, 100.0 / 3, 1e-12);
  EXPECT_NEAR(*first.rms_radial_px, std::sqrt((25.0 + 1.0) / 2), kExactPx);
  const LevelFigures& second = curves[0].levels[1];
  EXPECT_EQ(second.frames, 2);
  EXPECT_EQ(second.lost, 1);
  EXPECT_EQ(second.wrong, 0);
  EXPECT_NEAR(*second.rms_radial_px, 0.5, kExactPx);
  const LevelFigures& third = curves[0].levels[2];
  EXPECT_EQ(third.frames, 1);
  EXPECT_EQ(third.ok, 0);
  EXPECT_DOUBLE_EQ(third.lost_percent, 100);
  EXPECT_FALSE(third.rms_radial_px);

  EXPECT_EQ(curves[1].method, "other");
  EXPECT_EQ(curves[1].levels[0].ok, 1);
  EXPECT_EQ(curves[1].levels[0].lost, 2);
  EXPECT_EQ(curves[1].levels[0].wrong, 0);
  EXPECT_NEAR(*curves[1].levels[0].rms_radial_px, 2, kExactPx);
  EXPECT_EQ(curves[1].levels[1].lost, 2);
}

TEST(RobustnessOptions, FactorsMustBeKnownDistinctAndOfTheRobustnessSuite) {
  ExperimentOptions options;
  options.out_dir = "/tmp/unused";
  options.suite = kRobustnessSuite;
  options.factors = {"noise", "jpeg"};
  EXPECT_NO_THROW(options.Check());
  options.factors = {"noise", "no-such-factor"};
  EXPECT_THROW(options.Check(), InputError);
  options.factors = {"noise", "noise"};
  EXPECT_THROW(options.Check(), InputError);
  options.factors = {"noise"};
  options.suite = "paper";
  EXPECT_THROW(options.Check(), InputError);
  options.factors.clear();
  EXPECT_THROW(RunRobustness(options), InputError);  // not the robustness suite
}

}  // namespace
}  // namespace drogue
