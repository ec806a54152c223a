#include "drogue/center/subpixel_edges.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "drogue/util/error.h"

namespace drogue {
namespace {

// Integral of the standard normal CDF: d/du G(u) = Phi(u).
double IntegratedPhi(double u) {
  const double phi = std::exp(-0.5 * u * u) / std::sqrt(2 * CV_PI);
  return u * 0.5 * std::erfc(-u / std::sqrt(2.0)) + phi;
}

// A vertical step edge at u = edge_u (dark `low` left, bright `high` right), blurred by a
// Gaussian of `blur_px` and integrated over each pixel's area, plus noise; CV_64F.
cv::Mat RenderStep(double edge_u, double blur_px, double low, double high, double noise,
                   unsigned seed, cv::Size size = {64, 16}) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss(0.0, noise);
  cv::Mat image(size, CV_64F);
  for (int v = 0; v < size.height; ++v) {
    for (int u = 0; u < size.width; ++u) {
      const double covered = blur_px * (IntegratedPhi((u + 0.5 - edge_u) / blur_px) -
                                        IntegratedPhi((u - 0.5 - edge_u) / blur_px));
      image.at<double>(v, u) = low + (high - low) * covered + (noise > 0 ? gauss(rng) : 0);
    }
  }
  return image;
}

TEST(SampleLine, InterpolatesALinearRampExactly) {
  cv::Mat ramp(20, 30, CV_32F);
  for (int v = 0; v < ramp.rows; ++v)
    for (int u = 0; u < ramp.cols; ++u) ramp.at<float>(v, u) = 2.0f * u + 3.0f * v;
  const LineProfile profile = SampleLine(ramp, {2.25, 3.5}, {10.25, 9.5}, 0.5);
  ASSERT_EQ(profile.values.size(), 21u);  // length 10, step 0.5, both ends included
  for (size_t i = 0; i < profile.values.size(); ++i) {
    const cv::Point2d p = profile.PointAt(i * 0.5);
    EXPECT_NEAR(profile.values[i], 2 * p.x + 3 * p.y, 1e-4);
  }
  EXPECT_NEAR(profile.PointAt(10).x, 10.25, 1e-12);
  EXPECT_NEAR(profile.PointAt(10).y, 9.5, 1e-12);
}

TEST(SampleLine, ThrowsOnBadInput) {
  EXPECT_THROW(SampleLine(cv::Mat(), {0, 0}, {5, 0}, 1), InputError);
  EXPECT_THROW(SampleLine(cv::Mat(5, 5, CV_8UC3), {0, 0}, {5, 0}, 1), InputError);
  EXPECT_THROW(SampleLine(cv::Mat(5, 5, CV_8U), {1, 1}, {1, 1}, 1), InputError);
  EXPECT_THROW(SampleLine(cv::Mat(5, 5, CV_8U), {0, 0}, {4, 0}, 0), InputError);
}

TEST(FindSubpixelEdges, LocatesANoiseFreeBlurredStepWithinTwoHundredthsOfAPixel) {
  constexpr double kTolPx = 0.02;
  for (double edge_u : {30.0, 30.17, 30.5, 30.83}) {
    const cv::Mat image = RenderStep(edge_u, 1.0, 40, 160, 0, 1);
    const LineProfile profile = SampleLine(image, {0, 8}, {63, 8}, 1.0);
    const auto edges = FindSubpixelEdges({}, profile);
    ASSERT_EQ(edges.size(), 1u) << "edge at " << edge_u;
    EXPECT_NEAR(edges[0].position_px, edge_u, kTolPx);
    EXPECT_NEAR(edges[0].point_px.x, edge_u, kTolPx);
    EXPECT_EQ(edges[0].polarity, EdgePolarity::kDarkToBright);
    // Peak of the derivative: contrast / (sqrt(2 pi) sigma) with sigma^2 the sum of the
    // variances of the blur (1), the pixel area (1/12), the smoothing (1) and the central
    // difference (1/3).
    EXPECT_NEAR(edges[0].strength, 120 / std::sqrt(2 * CV_PI * (1 + 1.0 / 12 + 1 + 1.0 / 3)), 0.5);
  }
}

TEST(FindSubpixelEdges, LocatesANoisyStepInEightBitImageWithinATenthOfAPixel) {
  constexpr double kTolPx = 0.1;
  constexpr double kEdgeU = 30.37;
  cv::Mat image8;
  // Contrast 200 against noise of 2 gray levels: the position noise is a fraction of kTolPx.
  RenderStep(kEdgeU, 1.0, 40, 240, 2.0, 11).convertTo(image8, CV_8U);  // rounds
  SubpixelEdgeOptions options;
  options.min_strength = 20;  // well above the noise's smoothed gradient (below 1 per px)
  for (int v = 0; v < image8.rows; ++v) {
    const auto edges = FindSubpixelEdges(options, SampleLine(image8, {0, double(v)}, {63, double(v)}, 1.0));
    ASSERT_EQ(edges.size(), 1u) << "row " << v;
    EXPECT_NEAR(edges[0].point_px.x, kEdgeU, kTolPx) << "row " << v;
  }
}

TEST(FindSubpixelEdges, ReportsPolarityAlongTheLineAndFiltersOnIt) {
  const cv::Mat image = RenderStep(30.3, 1.0, 40, 160, 0, 1);
  const LineProfile backwards = SampleLine(image, {63, 8}, {0, 8}, 1.0);
  const auto edges = FindSubpixelEdges({}, backwards);
  ASSERT_EQ(edges.size(), 1u);
  EXPECT_EQ(edges[0].polarity, EdgePolarity::kBrightToDark);
  EXPECT_NEAR(edges[0].point_px.x, 30.3, 0.02);
  SubpixelEdgeOptions rising;
  rising.polarity = EdgePolarity::kDarkToBright;
  EXPECT_TRUE(FindSubpixelEdges(rising, backwards).empty());
}

TEST(FindSubpixelEdges, LocatesAStepCrossedObliquely) {
  const cv::Mat image = RenderStep(30.3, 1.0, 40, 160, 0, 1, {64, 64});
  // 30 degrees from the edge normal, half-pixel steps.
  const cv::Point2d from(10, 20), to(50, 20 + 40 * std::tan(CV_PI / 6));
  const auto edges = FindSubpixelEdges({}, SampleLine(image, from, to, 0.5));
  ASSERT_EQ(edges.size(), 1u);
  EXPECT_NEAR(edges[0].point_px.x, 30.3, 0.05);
}

TEST(FindSubpixelEdges, FindsNoEdgeInAFlatImage) {
  const cv::Mat flat(16, 64, CV_8U, cv::Scalar(100));
  EXPECT_TRUE(FindSubpixelEdges({}, SampleLine(flat, {0, 8}, {63, 8}, 1.0)).empty());
  EXPECT_TRUE(FindSubpixelEdges({}, SampleLine(flat, {0, 8}, {2, 8}, 1.0)).empty());
}

}  // namespace
}  // namespace drogue
