#include "drogue/track/motion_predictor.h"

#include <cmath>

#include <gtest/gtest.h>

#include "drogue/util/error.h"

namespace drogue {
namespace {

constexpr double kTolerance = 1e-9;  // px and mm: the prediction is exact for such motions

TEST(MotionPredictor, PredictsOnlyFromTwoMeasurementsSinceTheLastReset) {
  MotionPredictor predictor({});
  EXPECT_FALSE(predictor.HasHistory());
  predictor.Measure({{100, 200, 50, 60}, {125, 230}, 2000});
  EXPECT_TRUE(predictor.HasHistory());
  EXPECT_FALSE(predictor.Predict());  // no velocity yet
  predictor.Measure({{100, 200, 50, 60}, {125, 230}, 2000});
  const std::optional<MotionPrediction> p = predictor.Predict();
  ASSERT_TRUE(p);  // at rest: where it was
  EXPECT_EQ(p->box_full_px, cv::Rect2d(100, 200, 50, 60));
  EXPECT_EQ(p->center_px, cv::Point2d(125, 230));
  EXPECT_EQ(p->depth_mm, 2000);
  predictor.Reset();
  EXPECT_FALSE(predictor.HasHistory());
  EXPECT_FALSE(predictor.Predict());
}

// Frame i of a drogue moving in the image at constant acceleration, its box 500 px wide at
// 2000 mm (inversely proportional to the depth) and centered 20 px left of the center point
// (the parallax of the hole behind the rim).
MotionPrediction Accelerating(int i) {
  const cv::Point2d center(310 + 8.0 * i + 0.5 * i * i, 395 - 3.5 * i - 0.25 * i * i);
  const double depth_mm = 2400 - 20.0 * i + 1.0 * i * i;
  const double side = 500 * 2000 / depth_mm;
  return {{center.x - 20 - side / 2, center.y - side / 2, side, side}, center, depth_mm};
}

TEST(MotionPredictor, ExtrapolatesAConstantAccelerationAndScalesTheBoxWithTheDepth) {
  MotionPredictor predictor({});
  for (int i = 0; i < 4; ++i) predictor.Measure(Accelerating(i));
  const std::optional<MotionPrediction> p = predictor.Predict();
  ASSERT_TRUE(p);
  const MotionPrediction truth = Accelerating(4);
  EXPECT_NEAR(p->center_px.x, truth.center_px.x, kTolerance);
  EXPECT_NEAR(p->center_px.y, truth.center_px.y, kTolerance);
  EXPECT_NEAR(p->depth_mm, truth.depth_mm, kTolerance);
  EXPECT_NEAR(p->box_full_px.x, truth.box_full_px.x, kTolerance);
  EXPECT_NEAR(p->box_full_px.y, truth.box_full_px.y, kTolerance);
  EXPECT_NEAR(p->box_full_px.width, truth.box_full_px.width, kTolerance);
  EXPECT_NEAR(p->box_full_px.height, truth.box_full_px.height, kTolerance);
}

TEST(MotionPredictor, ExtrapolatesAConstantVelocityFromTwoMeasurements) {
  MotionPredictor predictor({});
  predictor.Measure({{100, 200, 50, 50}, {125, 225}, 2000});
  predictor.Measure({{110, 195, 50, 50}, {135, 220}, 1990});
  const std::optional<MotionPrediction> p = predictor.Predict();
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->center_px.x, 145, kTolerance);
  EXPECT_NEAR(p->center_px.y, 215, kTolerance);
  EXPECT_NEAR(p->depth_mm, 1980, kTolerance);
  const double side = 50 * 1990 / 1980.0;
  EXPECT_NEAR(p->box_full_px.x, 145 - side / 2, kTolerance);
  EXPECT_NEAR(p->box_full_px.y, 215 - side / 2, kTolerance);
  EXPECT_NEAR(p->box_full_px.width, side, kTolerance);
}

TEST(MotionPredictor, SaysWhetherThePredictedBoxComesFromAMeasuredOutline) {
  MotionPredictor predictor({});
  predictor.Measure({{100, 200, 50, 50}, {125, 225}, 2000, true});
  predictor.Measure({{110, 195, 50, 50}, {135, 220}, 1990, true});
  ASSERT_TRUE(predictor.Predict());
  EXPECT_TRUE(predictor.Predict()->box_is_outline);
  predictor.Measure({{120, 190, 50, 50}, {145, 215}, 1980, false});  // a tracked box
  ASSERT_TRUE(predictor.Predict());
  EXPECT_FALSE(predictor.Predict()->box_is_outline);
}

TEST(MotionPredictor, PredictsNothingBehindTheCamera) {
  MotionPredictor predictor({});
  predictor.Measure({{0, 0, 40, 40}, {20, 20}, 300});
  predictor.Measure({{0, 0, 80, 80}, {40, 40}, 150});  // would be at 0 mm
  EXPECT_FALSE(predictor.Predict());
}

TEST(MotionPredictor, ConfirmsOnlyAMeasurementWithinTheTolerances) {
  MotionPredictorOptions options;
  options.max_center_error_fraction = 0.05;  // 10 px of a 200 px box
  options.max_size_error = 0.1;              // 20 px
  const MotionPredictor predictor(options);
  const MotionPrediction p{{100, 100, 200, 200}, {205, 195}, 2000};
  EXPECT_TRUE(predictor.Confirms(p, {205, 195}, std::nullopt));
  EXPECT_TRUE(predictor.Confirms(p, {211, 202.9}, std::nullopt));  // off by 9.9 px
  EXPECT_FALSE(predictor.Confirms(p, {212, 203}, std::nullopt));   // 10.6 px
  EXPECT_TRUE(predictor.Confirms(p, {205, 195}, cv::Rect2d(100, 100, 200, 200)));
  EXPECT_TRUE(predictor.Confirms(p, {205, 195}, cv::Rect2d(91, 91, 218, 218)));    // 9 % larger
  EXPECT_FALSE(predictor.Confirms(p, {205, 195}, cv::Rect2d(88, 100, 224, 200)));  // 12 % wider
  EXPECT_FALSE(predictor.Confirms(p, {205, 195}, cv::Rect2d(100, 112, 200, 176))); // 12 % lower
  EXPECT_FALSE(predictor.Confirms(p, {205, 195}, cv::Rect2d(112, 100, 200, 200)));  // 12 px
  EXPECT_FALSE(predictor.Confirms(p, {212, 203}, cv::Rect2d(100, 100, 200, 200)));
}

TEST(MotionPredictor, RejectsBadOptions) {
  MotionPredictorOptions options;
  options.max_center_error_fraction = -0.1;
  EXPECT_THROW(MotionPredictor{options}, InputError);
  options = {};
  options.max_size_error = std::nan("");
  EXPECT_THROW(MotionPredictor{options}, InputError);
}

}  // namespace
}  // namespace drogue
