#include "drogue/match/row_zncc.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "drogue/match/test_texture.h"
#include "drogue/util/error.h"

namespace drogue {
namespace {

// The vertex of a sampled parabola is recovered to rounding.
constexpr double kExactTolerance = 1e-12;
// A ZNCC peak is a parabola only near its top: for this texture (wavelengths of 14 px and
// more) the three-point vertex is biased by a few hundredths of a pixel.
constexpr double kSubpixelShiftTolerancePx = 0.05;

TEST(ZnccPeak, FindsTheVertexOfAParabolaBetweenSteps) {
  std::vector<double> scores;
  for (int i = 0; i < 6; ++i) scores.push_back(0.9 - 0.1 * (i - 2.3) * (i - 2.3));
  const ZnccPeak peak = FindZnccPeak(scores);
  EXPECT_EQ(peak.index, 2);
  EXPECT_TRUE(peak.bracketed);
  EXPECT_NEAR(peak.index + peak.offset, 2.3, kExactTolerance);
  EXPECT_DOUBLE_EQ(peak.zncc, scores[2]);
}

TEST(ZnccPeak, GivesNoOffsetAtTheEndOfTheScores) {
  const ZnccPeak peak = FindZnccPeak(std::vector<double>{0.2, 0.5, 0.9});
  EXPECT_EQ(peak.index, 2);
  EXPECT_FALSE(peak.bracketed);
  EXPECT_EQ(peak.offset, 0);
  EXPECT_THROW(FindZnccPeak(std::vector<double>{}), InputError);
}

// A smooth texture of three plane waves, columns shifted by shift_px.
cv::Mat Texture(cv::Size size, double shift_px) {
  cv::Mat image(size, CV_32F);
  for (int y = 0; y < size.height; ++y) {
    for (int x = 0; x < size.width; ++x) {
      const double u = x - shift_px;
      image.at<float>(y, x) = static_cast<float>(
          128 + 50 * std::sin(0.3 * u + 0.2 * y) + 30 * std::sin(0.17 * u - 0.4 * y + 1) +
          20 * std::cos(0.45 * u + 0.1 * y));
    }
  }
  return image;
}

TEST(MatchAlongRows, RecoversAKnownSubpixelShift) {
  constexpr int kHalf = 10, kCenter = 60;
  const cv::Mat left = Texture({160, 2 * kHalf + 1}, 0);
  const cv::Mat patch = left.colRange(kCenter - kHalf, kCenter + kHalf + 1);
  for (double shift_px : {7.0, 7.3, -12.6}) {
    const std::optional<RowMatch> match =
        MatchAlongRows(patch, Texture(left.size(), shift_px), kCenter - 30, kCenter + 30);
    ASSERT_TRUE(match);
    EXPECT_NEAR(match->column_px, kCenter + shift_px, kSubpixelShiftTolerancePx) << shift_px;
    EXPECT_GT(match->zncc, 0.99);
  }
}

TEST(MatchAlongRows, GivesNothingWhenTheRangeIsOutsideTheSearchImage) {
  const cv::Mat image = Texture({100, 11}, 0);
  EXPECT_FALSE(MatchAlongRows(image.colRange(0, 11), image, 200, 300));
  EXPECT_FALSE(MatchAlongRows(image.colRange(0, 11), image.rowRange(0, 5), 10, 50));
}

// A 9-px patch's ZNCC peak is far from a parabola over three steps: the vertex is pulled
// towards the integer step ("pixel locking"), at 0.4 px off it by up to 0.2 px at single
// pixels; over the texture's phases the pulls nearly cancel (0.01 px on the mean).
constexpr double kDenseShiftTolerancePx = 0.2;
constexpr double kDenseMeanShiftTolerancePx = 0.03;

TEST(MatchRowsDense, RecoversAKnownDisparityAtEveryPixel) {
  // Pixel x of `image` shows the texture at x; `other` shows it at x - 23.4, and, with its
  // columns counted from 10 px later (column_offset_px = 10), at x - 23.4 - 10.
  const cv::Mat image = Texture({220, 60}, 0);
  const cv::Rect region(40, 10, 120, 40);
  for (const int offset : {0, 10}) {
    const cv::Mat other = Texture(image.size(), -23.4 + offset);
    const DenseRowMatches m = MatchRowsDense(image, other, region, offset, 1, 15, 30, 4);
    EXPECT_NEAR(cv::mean(m.disparity_px)[0], 23.4, kDenseMeanShiftTolerancePx);
    for (int i = 0; i < region.height; ++i) {
      for (int j = 0; j < region.width; ++j) {
        ASSERT_GT(m.zncc.at<double>(i, j), 0.95) << i << " " << j;  // at 0.4 px off an integer step
        EXPECT_NEAR(m.disparity_px.at<double>(i, j), 23.4, kDenseShiftTolerancePx);
      }
    }
  }
}

TEST(MatchRowsDense, FindsNoGoodMatchOutsideTheRangeOrWithoutContrast) {
  const cv::Mat image = RandomTexture({220, 60}, 3);
  // The true disparity 0 lies outside 5..20.
  const DenseRowMatches outside = MatchRowsDense(image, image, {40, 10, 30, 20}, 0, 1, 5, 20, 4);
  EXPECT_EQ(cv::countNonZero(outside.zncc > 0.8), 0);
  cv::Mat flat = image.clone();
  flat(cv::Rect(80, 0, 40, 60)).setTo(100);
  const DenseRowMatches plain = MatchRowsDense(flat, image, {90, 10, 20, 20}, 0, 1, -5, 5, 4);
  EXPECT_EQ(cv::countNonZero(plain.zncc != -1), 0);
  EXPECT_THROW(MatchRowsDense(image, image.rowRange(0, 30), {40, 10, 30, 20}, 0, 1, 5, 20, 4),
               InputError);
}

}  // namespace
}  // namespace drogue
