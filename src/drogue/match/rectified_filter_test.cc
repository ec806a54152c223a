#include "drogue/match/rectified_filter.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "drogue/match/feature_match.h"
#include "drogue/match/test_texture.h"

namespace drogue {
namespace {

double Median(std::vector<double> values) {
  if (values.empty()) return 0;
  const auto middle = values.begin() + values.size() / 2;
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

// right(x, y) = left(x + disparity, y): every point has the given disparity.
cv::Mat ShiftLeftByDisparity(const cv::Mat& left, double disparity_px) {
  const cv::Matx23d right_to_left(1, 0, disparity_px, 0, 1, 0);
  cv::Mat right;
  cv::warpAffine(left, right, right_to_left, left.size(), cv::INTER_CUBIC | cv::WARP_INVERSE_MAP,
                 cv::BORDER_REFLECT);
  return right;
}

std::vector<double> AbsoluteErrors(const std::vector<double>& disparities, double truth) {
  std::vector<double> errors;
  for (double d : disparities) errors.push_back(std::abs(d - truth));
  return errors;
}

RectifiedFilterResult MatchAndFilter(const cv::Mat& left, const cv::Mat& right) {
  const FeatureMatchResult matched = MatchFeatures(FeatureMatchOptions(), left, right);
  EXPECT_TRUE(matched.success) << matched.message;
  return FilterRectifiedMatches(RectifiedFilterOptions(), left, right, matched.matches);
}

TEST(FilterRectifiedMatches, RecoversASubPixelConstantDisparity) {
  constexpr double kDisparityPx = 12.3;
  constexpr double kMedianTolerancePx = 0.1;
  const cv::Mat left = RandomTexture({320, 240}, 21);
  const cv::Mat right = ShiftLeftByDisparity(left, kDisparityPx);
  const RectifiedFilterResult result = MatchAndFilter(left, right);
  ASSERT_TRUE(result.success) << result.message;
  EXPECT_GE(result.num_refined, 200);
  const std::vector<double> errors = AbsoluteErrors(result.disparity_px, kDisparityPx);
  std::printf("constant disparity %.1f px: %d matches, median error %.4f px\n", kDisparityPx,
              result.num_refined, Median(errors));
  EXPECT_LT(Median(errors), kMedianTolerancePx);
  for (size_t i = 0; i < result.matches.size(); ++i) {
    const PointMatch& m = result.matches[i];
    EXPECT_DOUBLE_EQ(m.point2_px.y, m.point1_px.y);
    EXPECT_NEAR(m.point1_px.x - m.point2_px.x, result.disparity_px[i], 1e-9);
  }
}

// Each match's search starts fresh: a match whose best step lies below its initial disparity
// and scores lower than the previous match's best is still found.
TEST(FilterRectifiedMatches, FindsABestStepBelowTheStartAfterABetterScoringMatch) {
  constexpr double kDisparityPx = 10;
  constexpr double kTolerancePx = 0.5;  // a wrong integer step is off by >= 1.5 px
  const cv::Mat left = RandomTexture({320, 240}, 23);
  cv::Mat right = ShiftLeftByDisparity(left, kDisparityPx);
  // Noise around the second match's right patch only: its best ZNCC is well below 1.
  cv::Mat noise(21, 31, CV_16S), patch;
  cv::RNG(7).fill(noise, cv::RNG::NORMAL, 0, 6.0);
  cv::Mat region = right(cv::Rect(185, 110, 31, 21));
  region.convertTo(patch, CV_16S);
  patch += noise;
  patch.convertTo(region, CV_8U);
  const std::vector<PointMatch> matches = {
      {{100, 60}, {100 - kDisparityPx, 60}},       // exact: ZNCC ~1 at the start
      {{210, 120}, {210 - kDisparityPx - 2, 120}},  // starts 2 px too far: best step -2
  };
  RectifiedFilterOptions options;
  options.min_matches = 1;
  options.min_zncc = 0.3;
  const RectifiedFilterResult result = FilterRectifiedMatches(options, left, right, matches);
  ASSERT_TRUE(result.success) << result.message;
  ASSERT_EQ(result.disparity_px.size(), 2u);
  EXPECT_NEAR(result.disparity_px[0], kDisparityPx, kTolerancePx);
  EXPECT_NEAR(result.disparity_px[1], kDisparityPx, kTolerancePx);
}

TEST(FilterRectifiedMatches, RecoversTheDisparityFromNoisyImages) {
  constexpr double kDisparityPx = 7.6;
  constexpr double kMedianTolerancePx = 0.15;
  const cv::Mat left = RandomTexture({320, 240}, 22);
  const cv::Mat right = ShiftLeftByDisparity(left, kDisparityPx);
  cv::Mat noisy_left, noisy_right;
  cv::RNG rng(5);
  for (auto [clean, noisy] : {std::pair{&left, &noisy_left}, std::pair{&right, &noisy_right}}) {
    cv::Mat noise(clean->size(), CV_16S);
    rng.fill(noise, cv::RNG::NORMAL, 0, 3.0);  // 3 gray levels
    cv::Mat sum;
    clean->convertTo(sum, CV_16S);
    sum += noise;
    sum.convertTo(*noisy, CV_8U);
  }
  const RectifiedFilterResult result = MatchAndFilter(noisy_left, noisy_right);
  ASSERT_TRUE(result.success) << result.message;
  EXPECT_GE(result.num_refined, 100);
  EXPECT_LT(Median(AbsoluteErrors(result.disparity_px, kDisparityPx)), kMedianTolerancePx);
}

TEST(FilterRectifiedMatches, KeepsOnlyRowConsistentMatchesInTheDisparityRange) {
  const cv::Mat image = RandomTexture({200, 100}, 23);
  RectifiedFilterOptions options;
  options.refine = false;
  options.min_matches = 1;
  options.min_disparity_px = 2;
  options.max_disparity_px = 40;
  const std::vector<PointMatch> matches = {
      {{100, 50}, {90, 50.5}},  // kept: d = 10, rows 0.5 px apart
      {{100, 50}, {90, 52}},    // rows 2 px apart
      {{100, 50}, {105, 50}},   // negative disparity
      {{100, 50}, {99, 50}},    // d = 1 < min
      {{100, 50}, {50, 50}},    // d = 50 > max
  };
  const RectifiedFilterResult result = FilterRectifiedMatches(options, image, image, matches);
  EXPECT_TRUE(result.success);
  EXPECT_EQ(result.num_input, 5);
  EXPECT_EQ(result.num_row_consistent, 4);
  EXPECT_EQ(result.num_disparity_in_range, 1);
  ASSERT_EQ(result.num_refined, 1);
  EXPECT_DOUBLE_EQ(result.disparity_px[0], 10.0);
}

TEST(FilterRectifiedMatches, FailsCleanlyOnTexturelessImages) {
  const cv::Mat flat(100, 200, CV_8U, cv::Scalar(90));
  const std::vector<PointMatch> matches(20, PointMatch{{100, 50}, {90, 50}});
  const RectifiedFilterResult result =
      FilterRectifiedMatches(RectifiedFilterOptions(), flat, flat, matches);
  EXPECT_FALSE(result.success);
  EXPECT_EQ(result.num_disparity_in_range, 20);
  EXPECT_EQ(result.num_refined, 0);
}

// OpenCV's sample of the Middlebury "Aloe" pair (package opencv-doc): rectified, 1282x1110,
// with the ground-truth disparity of the left image in aloeGT.png. Its gray value is the
// disparity in pixels, rounded to an integer (0 = unknown): the median of truth / measured
// disparity over our matches is 0.996, and the GT's largest value, 211 px, fits this size.
TEST(FilterRectifiedMatches, AgreesWithTheGroundTruthOfTheMiddleburyAloePair) {
  constexpr double kTolerancePx = 1.5;
  const std::filesystem::path dir = DROGUE_OPENCV_SAMPLES_DIR;
  const cv::Mat left = cv::imread((dir / "aloeL.jpg").string(), cv::IMREAD_GRAYSCALE);
  const cv::Mat right = cv::imread((dir / "aloeR.jpg").string(), cv::IMREAD_GRAYSCALE);
  const cv::Mat truth = cv::imread((dir / "aloeGT.png").string(), cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(left.empty() || right.empty() || truth.empty())
      << "aloeL.jpg/aloeR.jpg/aloeGT.png missing in " << dir << " (package opencv-doc)";
  const RectifiedFilterOptions filter_options;
  FeatureMatchOptions match_options;
  match_options.row_band_px = filter_options.max_row_difference_px;
  const FeatureMatchResult matched = MatchFeatures(match_options, left, right);
  ASSERT_TRUE(matched.success) << matched.message;
  const RectifiedFilterResult result =
      FilterRectifiedMatches(filter_options, left, right, matched.matches);
  ASSERT_TRUE(result.success) << result.message;
  std::vector<double> errors;
  for (size_t i = 0; i < result.matches.size(); ++i) {
    const cv::Point2d& p = result.matches[i].point1_px;
    const int truth_px = truth.at<uchar>(cvRound(p.y), cvRound(p.x));
    if (truth_px > 0) errors.push_back(std::abs(truth_px - result.disparity_px[i]));
  }
  const double within =
      std::count_if(errors.begin(), errors.end(), [&](double e) { return e <= kTolerancePx; }) /
      static_cast<double>(std::max<size_t>(errors.size(), 1));
  std::printf(
      "aloe: %d matches, %zu with ground truth, %.2f%% within %.1f px, median error %.3f px\n",
      result.num_refined, errors.size(), 100 * within, kTolerancePx, Median(errors));
  EXPECT_GE(errors.size(), 1000u);
  EXPECT_GE(within, 0.95);
}

}  // namespace
}  // namespace drogue
