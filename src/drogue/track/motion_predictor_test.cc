#include "drogue/track/motion_predictor.h"

#include <cmath>

#include <gtest/gtest.h>

#include "drogue/util/error.h"

namespace drogue {
namespace {

constexpr double kTolerance = 1e-9;  // px and mm: the prediction is exact for constant velocity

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

TEST(MotionPredictor, ExtrapolatesAConstantMotionAndScalesTheBoxWithTheDepth) {
  // A drogue approaching: each frame the box's center moves (+7.5, -3) px, the center point
  // (off the box's by parallax) (+8, -3.5) px, the depth shrinks by 20 mm and the box's
  // side is 500 px at 2000 mm, inversely proportional. Measured in frames 0..3; frame 4
  // is predicted.
  MotionPredictor predictor({});
  const auto side = [](double depth_mm) { return 500 * 2000 / depth_mm; };
  for (int i = 0; i < 4; ++i) {
    const double depth_mm = 2400 - 20.0 * i;
    predictor.Measure({{300 + 7.5 * i - side(depth_mm) / 2, 400 - 3.0 * i - side(depth_mm) / 2,
                        side(depth_mm), side(depth_mm)},
                       {310 + 8.0 * i, 395 - 3.5 * i},
                       depth_mm});
  }
  const std::optional<MotionPrediction> p = predictor.Predict();
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->depth_mm, 2320, kTolerance);
  EXPECT_NEAR(p->box_full_px.width, side(2320), kTolerance);
  EXPECT_NEAR(p->box_full_px.height, side(2320), kTolerance);
  EXPECT_NEAR(p->box_full_px.x, 330 - side(2320) / 2, kTolerance);
  EXPECT_NEAR(p->box_full_px.y, 388 - side(2320) / 2, kTolerance);
  EXPECT_NEAR(p->center_px.x, 342, kTolerance);
  EXPECT_NEAR(p->center_px.y, 381, kTolerance);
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
