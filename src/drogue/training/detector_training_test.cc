#include "drogue/training/detector_training.h"

#include <gtest/gtest.h>

#include "drogue/util/error.h"

namespace drogue {
namespace {

TEST(TrainDetector, IsDeterministicForASeed) {
  DetectorTrainingOptions options;
  options.seed = 11;
  options.scenes.supersampling = 1;
  options.positive_renders = 1;
  options.negative_renders = 1;
  options.photo_scales = {};  // renders only: fast
  options.random_negatives_per_image = 20;
  options.bootstrap_rounds = 1;
  options.boost.num_trees = 6;
  DetectorTrainingReport first_report, second_report;
  const BoostedModel first = TrainDetector(options, &first_report);
  const BoostedModel second = TrainDetector(options, &second_report);
  EXPECT_EQ(first_report.positives, options.jitters * 2);  // each crop also mirrored
  EXPECT_EQ(first_report.negatives, second_report.negatives);
  ASSERT_EQ(first.trees.size(), second.trees.size());
  for (size_t t = 0; t < first.trees.size(); ++t) {
    ASSERT_EQ(first.trees[t].size(), second.trees[t].size());
    for (size_t k = 0; k < first.trees[t].size(); ++k) {
      EXPECT_EQ(first.trees[t][k].feature, second.trees[t][k].feature);
      EXPECT_EQ(first.trees[t][k].threshold, second.trees[t][k].threshold);
      EXPECT_EQ(first.trees[t][k].value, second.trees[t][k].value);
    }
  }
  EXPECT_EQ(first.rejection_thresholds, second.rejection_thresholds);
}

TEST(RenderDetectorScene, KeepsTheDrogueInsideAndSeparatesHeldOutScenes) {
  SceneOptions options;
  options.supersampling = 1;
  const DetectorScene training = RenderDetectorScene(options, true, false, 1, 0);
  const DetectorScene held_out = RenderDetectorScene(options, true, true, 1, 0);
  ASSERT_TRUE(training.box_full_px && held_out.box_full_px);
  const cv::Rect2d image(0, 0, 1936, 1456);
  EXPECT_EQ((*training.box_full_px & image), *training.box_full_px);
  EXPECT_NE(*training.box_full_px, *held_out.box_full_px);  // other draws, other poses
  // Outline of a 240-mm drogue at 1.5-4 m: 167-446 px.
  EXPECT_GT(training.box_full_px->width, 150);
  EXPECT_LT(training.box_full_px->width, 480);
  options.max_distance_mm = 1000;
  EXPECT_THROW(RenderDetectorScene(options, true, false, 1, 0), InputError);
}

TEST(RenderDetectorScene, DrawsTheRandomizedAppearanceDeterministically) {
  SceneOptions options;
  options.supersampling = 1;
  const DetectorScene plain = RenderDetectorScene(options, true, false, 3, 1);
  options.appearance_fraction = 1;
  const DetectorScene first = RenderDetectorScene(options, true, false, 3, 1);
  const DetectorScene second = RenderDetectorScene(options, true, false, 3, 1);
  ASSERT_TRUE(first.box_full_px && plain.box_full_px);
  EXPECT_EQ(cv::norm(first.left_gray_full, second.left_gray_full, cv::NORM_INF), 0);
  EXPECT_GT(cv::norm(first.left_gray_full, plain.left_gray_full, cv::NORM_L1), 0);
  const cv::Rect2d image(0, 0, 1936, 1456);
  EXPECT_EQ((*first.box_full_px & image), *first.box_full_px);
  options.appearance_fraction = 1.5;
  EXPECT_THROW(RenderDetectorScene(options, true, false, 3, 1), InputError);
}

TEST(EvaluateDetector, ReportsEachSuiteApart) {
  DetectorEvaluationOptions options;
  options.positive_renders = 0;
  options.negative_renders = 0;
  options.suites = {"smoke"};  // 2 frames of a frontal drogue near 2 m
  options.suite_seeds = 1;
  const DetectorEvaluation evaluation = EvaluateDetector(options, *CreateDetector({}));
  ASSERT_EQ(evaluation.images.size(), 2u);
  const DetectorMetrics smoke = MetricsAt(evaluation, 20, 0.5, "smoke");
  EXPECT_EQ(smoke.drogue_renders, 2);
  EXPECT_EQ(smoke.true_positives, 2);  // the committed model finds both
  EXPECT_EQ(MetricsAt(evaluation, 20, 0.5).drogue_renders, 0);
  options.suites = {"no-such-suite"};
  EXPECT_THROW(options.Check(), InputError);
}

}  // namespace
}  // namespace drogue
