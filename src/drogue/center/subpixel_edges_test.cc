#include "drogue/center/subpixel_edges.h"

#include <algorithm>
#include <cmath>
#include <optional>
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

// A profile of samples 0, 1, ..: a step of `contrast` at `edge_px` on a profile rising by
// `slope_before` per px before it and `slope_after` after it, blurred by a Gaussian of
// `blur_px` and then averaged over a motion of `motion_px` (a box; 0 = none).
LineProfile KinkedStepProfile(double edge_px, double motion_px, double blur_px, double contrast,
                              double slope_before, double slope_after, int size = 64) {
  // The Gaussian blur of the step (contrast Phi) and of the kinked line (the blur of
  // max(y, 0) is blur_px IntegratedPhi(y / blur_px)).
  const auto blurred = [&](double y) {
    const double u = y / blur_px;
    const double ramp_after = blur_px * IntegratedPhi(u);
    return contrast * 0.5 * std::erfc(-u / std::sqrt(2.0)) + slope_after * ramp_after +
           slope_before * (y - ramp_after);
  };
  constexpr int kMotionSamples = 400;
  LineProfile profile;
  for (int i = 0; i < size; ++i) {
    double value = 0;
    for (int k = 0; k < kMotionSamples; ++k)
      value += blurred(i - edge_px + motion_px * ((k + 0.5) / kMotionSamples - 0.5));
    profile.values.push_back(value / kMotionSamples);
  }
  return profile;
}

// The single edge of `profile` with `position` (its slopes, 4 gray levels per px, are no
// edges).
double EdgePositionPx(const LineProfile& profile, EdgePosition position) {
  SubpixelEdgeOptions options;
  options.min_strength = 10;
  options.position = position;
  const std::vector<SubpixelEdge> edges = FindSubpixelEdges(options, profile);
  EXPECT_EQ(edges.size(), 1u);
  return edges.empty() ? 0 : edges[0].position_px;
}

TEST(FindSubpixelEdges, HalfMaximumMiddleLocatesAStepOnUnequalSlopes) {
  // The gradient peak's vertex moves by the slopes' difference times the blur's variance over
  // the contrast: ~0.2 px for a Gaussian of 2 px, pixels on the flat peak of a 10 px motion.
  // The half-maximum middle stays within kTolPx.
  constexpr double kTolPx = 0.05;
  for (double edge_px : {30.0, 30.3, 30.7}) {
    for (double slope_after : {4.0, -4.0}) {
      const LineProfile gaussian = KinkedStepProfile(edge_px, 0, 2.0, 120, 0, slope_after);
      EXPECT_NEAR(EdgePositionPx(gaussian, EdgePosition::kHalfMaximumMiddle), edge_px, kTolPx);
      EXPECT_GT(std::abs(EdgePositionPx(gaussian, EdgePosition::kGradientPeak) - edge_px), 0.1);
      const LineProfile moving = KinkedStepProfile(edge_px, 10, 1.0, 120, 0, slope_after);
      EXPECT_NEAR(EdgePositionPx(moving, EdgePosition::kHalfMaximumMiddle), edge_px, kTolPx);
      EXPECT_GT(std::abs(EdgePositionPx(moving, EdgePosition::kGradientPeak) - edge_px), 1.0);
    }
  }
}

TEST(FindSubpixelEdges, HalfMaximumMiddleFallsBackToTheVertexAtTheProfilesEnd) {
  // The step 2 px from the profile's start: its half maximum before it is not sampled.
  const LineProfile profile = KinkedStepProfile(2.0, 0, 1.0, 120, 0, 4);
  EXPECT_DOUBLE_EQ(EdgePositionPx(profile, EdgePosition::kHalfMaximumMiddle),
                   EdgePositionPx(profile, EdgePosition::kGradientPeak));
}

TEST(HalfMaximumCrossings, AreAGaussiansWidthAndAMotionsLengthApart) {
  // Gaussian: 2.355 sigma, sigma^2 the blur's (4), the smoothing's (1) and the central
  // difference's (1/3) variances; a 10 px motion: about 10 px. None at the profile's end.
  const auto width = [](const LineProfile& profile) {
    const std::vector<double> gradient = GradientAlongLine(profile, 1.0);
    const int peak = static_cast<int>(std::max_element(gradient.begin(), gradient.end()) -
                                      gradient.begin());
    const std::optional<std::pair<double, double>> crossings = HalfMaximumCrossings(gradient, peak);
    return crossings ? std::optional<double>(crossings->second - crossings->first) : std::nullopt;
  };
  const std::optional<double> gaussian = width(KinkedStepProfile(30.2, 0, 2.0, 120, 0, 0));
  ASSERT_TRUE(gaussian);
  EXPECT_NEAR(*gaussian, 2 * std::sqrt(2 * std::log(2.0)) * std::sqrt(4 + 1 + 1.0 / 3), 0.15);
  const std::optional<double> moving = width(KinkedStepProfile(30.2, 10, 1.0, 120, 0, 0));
  ASSERT_TRUE(moving);
  EXPECT_NEAR(*moving, 10, 0.5);
  EXPECT_FALSE(width(KinkedStepProfile(1.0, 0, 1.0, 120, 0, 0)));
}

TEST(HalfMaximumCrossings, LieHalfTheWidthEitherSideOfABlurredStep) {
  const LineProfile profile = KinkedStepProfile(30.2, 0, 2.0, 120, 0, 0);
  const std::vector<double> gradient = GradientAlongLine(profile, 1.0);
  const int peak = static_cast<int>(std::max_element(gradient.begin(), gradient.end()) -
                                    gradient.begin());
  const std::optional<std::pair<double, double>> crossings = HalfMaximumCrossings(gradient, peak);
  ASSERT_TRUE(crossings);
  // Linear interpolation between samples of a Gaussian 2.3 samples wide: a few hundredths.
  EXPECT_NEAR((crossings->first + crossings->second) / 2, 30.2, 0.05);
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
