#include "drogue/center/ellipse.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "drogue/util/error.h"

namespace drogue {
namespace {

struct TrueEllipse {
  cv::Point2d center_px{80.37, 62.81};
  double a_px = 40, b_px = 28, angle_deg = 25;
  bool Contains(double u, double v) const {
    const double t = angle_deg * CV_PI / 180;
    const double x = std::cos(t) * (u - center_px.x) + std::sin(t) * (v - center_px.y);
    const double y = -std::sin(t) * (u - center_px.x) + std::cos(t) * (v - center_px.y);
    return x * x / (a_px * a_px) + y * y / (b_px * b_px) <= 1;
  }
};

// A bright filled ellipse (200) on a dark background (40), anti-aliased by 8x8 supersampling
// of each pixel, blurred by a Gaussian of 1 px, plus noise; CV_8U.
cv::Mat RenderEllipse(const TrueEllipse& e, double noise, unsigned seed) {
  constexpr int kSuper = 8;
  cv::Mat image(128, 160, CV_64F);
  for (int v = 0; v < image.rows; ++v) {
    for (int u = 0; u < image.cols; ++u) {
      int inside = 0;
      for (int i = 0; i < kSuper; ++i)
        for (int j = 0; j < kSuper; ++j)
          inside += e.Contains(u - 0.5 + (j + 0.5) / kSuper, v - 0.5 + (i + 0.5) / kSuper);
      image.at<double>(v, u) = 40 + 160.0 * inside / (kSuper * kSuper);
    }
  }
  cv::GaussianBlur(image, image, cv::Size(0, 0), 1.0);
  if (noise > 0) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> gauss(0.0, noise);
    for (auto it = image.begin<double>(); it != image.end<double>(); ++it) *it += gauss(rng);
  }
  cv::Mat image8;
  image.convertTo(image8, CV_8U);
  return image8;
}

RadialEdgeOptions RimOptions() {
  RadialEdgeOptions options;
  options.min_radius_px = 10;
  options.max_radius_px = 60;
  options.num_rays = 72;
  options.edge.min_strength = 20;
  options.edge.polarity = EdgePolarity::kBrightToDark;
  return options;
}

const cv::Point2d kGuessOffsetPx(3.2, -2.1);

TEST(EllipseBaseline, RecoversTheCenterOfANoiseFreeEllipseWithinFiveHundredthsOfAPixel) {
  const TrueEllipse truth;
  const cv::Mat image = RenderEllipse(truth, 0, 1);
  const auto rim = FindRadialEdgePoints(RimOptions(), image, truth.center_px + kGuessOffsetPx);
  ASSERT_TRUE(rim.success) << rim.message;
  EXPECT_EQ(rim.points_px.size(), 72u);
  const auto fit = FitEllipseToPoints({}, rim.points_px);
  ASSERT_TRUE(fit.success) << fit.message;
  EXPECT_NEAR(fit.center_px.x, truth.center_px.x, 0.05);
  EXPECT_NEAR(fit.center_px.y, truth.center_px.y, 0.05);
  EXPECT_NEAR(std::max(fit.semi_axis1_px, fit.semi_axis2_px), truth.a_px, 0.3);
  EXPECT_NEAR(std::min(fit.semi_axis1_px, fit.semi_axis2_px), truth.b_px, 0.3);
  EXPECT_LT(fit.rms_distance_px, 0.1);
  EXPECT_GE(fit.num_inliers, 60);
}

TEST(EllipseBaseline, RecoversTheCenterOfANoisyEllipseWithinTwoTenthsOfAPixel) {
  const TrueEllipse truth;
  const cv::Mat image = RenderEllipse(truth, 5.0, 2);
  const auto rim = FindRadialEdgePoints(RimOptions(), image, truth.center_px + kGuessOffsetPx);
  ASSERT_TRUE(rim.success) << rim.message;
  const auto fit = FitEllipseToPoints({}, rim.points_px);
  ASSERT_TRUE(fit.success) << fit.message;
  EXPECT_NEAR(fit.center_px.x, truth.center_px.x, 0.2);
  EXPECT_NEAR(fit.center_px.y, truth.center_px.y, 0.2);
}

TEST(EllipseBaseline, RejectsTwentyPercentOutliers) {
  const TrueEllipse truth;
  const cv::Mat image = RenderEllipse(truth, 5.0, 3);
  auto rim = FindRadialEdgePoints(RimOptions(), image, truth.center_px + kGuessOffsetPx);
  ASSERT_TRUE(rim.success) << rim.message;
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(20, 140), v(15, 110);
  const size_t num_outliers = rim.points_px.size() / 4;  // 20% of the total
  for (size_t i = 0; i < num_outliers; ++i) rim.points_px.emplace_back(u(rng), v(rng));
  for (EllipseFitMethod method : {EllipseFitMethod::kDirect, EllipseFitMethod::kAms}) {
    EllipseFitOptions options;
    options.method = method;
    const auto fit = FitEllipseToPoints(options, rim.points_px);
    ASSERT_TRUE(fit.success) << fit.message;
    EXPECT_NEAR(fit.center_px.x, truth.center_px.x, 0.2);
    EXPECT_NEAR(fit.center_px.y, truth.center_px.y, 0.2);
    // Keeps most of the rim's points and drops most of the outliers.
    const int num_rim_points = static_cast<int>(rim.points_px.size() - num_outliers);
    EXPECT_GE(fit.num_inliers, num_rim_points - 10);
    EXPECT_LE(fit.num_inliers, num_rim_points + 3);
  }
}

TEST(EllipseBaseline, OutermostSelectionSkipsAnInnerEdge) {
  // A dark hole inside the bright ellipse gives each ray a stronger-or-equal inner edge.
  const TrueEllipse truth;
  cv::Mat image = RenderEllipse(truth, 0, 1);
  cv::circle(image, cv::Point(80, 63), 12, cv::Scalar(40), cv::FILLED);
  cv::GaussianBlur(image, image, cv::Size(0, 0), 1.0);
  RadialEdgeOptions options = RimOptions();
  options.min_radius_px = 2;
  options.edge.polarity = EdgePolarity::kAny;
  options.selection = RayEdgeSelection::kOutermost;
  const auto rim = FindRadialEdgePoints(options, image, truth.center_px);
  ASSERT_TRUE(rim.success) << rim.message;
  const auto fit = FitEllipseToPoints({}, rim.points_px);
  ASSERT_TRUE(fit.success) << fit.message;
  EXPECT_NEAR(std::max(fit.semi_axis1_px, fit.semi_axis2_px), truth.a_px, 0.5);
}

TEST(EllipseBaseline, FailsCleanlyWithTooFewPoints) {
  const auto fit = FitEllipseToPoints({}, {{0, 0}, {10, 0}, {0, 10}, {10, 10}});
  EXPECT_FALSE(fit.success);
  EXPECT_FALSE(fit.message.empty());
  EXPECT_FALSE(FitEllipseToPoints({}, {}).success);
}

TEST(EllipseBaseline, FailsCleanlyOnCollinearPoints) {
  std::vector<cv::Point2d> line;
  for (int i = 0; i < 20; ++i) line.emplace_back(i, 2 * i);
  const auto fit = FitEllipseToPoints({}, line);  // OpenCV returns a needle-thin ellipse
  EXPECT_FALSE(fit.success);
  EXPECT_EQ(fit.message, "degenerate ellipse");
}

TEST(EllipseBaseline, FindsNoRimInAFlatImage) {
  const cv::Mat flat(128, 160, CV_8U, cv::Scalar(90));
  const auto rim = FindRadialEdgePoints(RimOptions(), flat, {80, 64});
  EXPECT_FALSE(rim.success);
  EXPECT_TRUE(rim.points_px.empty());
}

TEST(RadialEdgeOptions, CheckNamesTheBadField) {
  RadialEdgeOptions options;
  options.max_radius_px = options.min_radius_px;
  EXPECT_THROW(options.Check(), InputError);
}

}  // namespace
}  // namespace drogue
