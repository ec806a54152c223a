#include "drogue/match/feature_match.h"

#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "drogue/match/test_texture.h"
#include "drogue/util/error.h"

namespace drogue {
namespace {

constexpr double kTruthTolerancePx = 2.0;  // a match this close to the known warp is true

// A textured image and its copy turned by 12 degrees about the center and shifted by
// (9.5, -6.25) px; `image2_from_image1` is that affine map.
struct WarpedPair {
  cv::Mat image1, image2;
  cv::Matx23d image2_from_image1;
};

WarpedPair MakeWarpedPair(cv::Size size) {
  WarpedPair pair;
  pair.image1 = RandomTexture(size, 7);
  cv::Mat rotation =
      cv::getRotationMatrix2D({(size.width - 1) / 2.0f, (size.height - 1) / 2.0f}, 12.0, 1.0);
  rotation.at<double>(0, 2) += 9.5;
  rotation.at<double>(1, 2) += -6.25;
  pair.image2_from_image1 = cv::Matx23d(rotation);
  cv::warpAffine(pair.image1, pair.image2, rotation, size, cv::INTER_CUBIC, cv::BORDER_REFLECT);
  return pair;
}

double WarpError(const WarpedPair& pair, const PointMatch& m) {
  const cv::Vec3d p(m.point1_px.x, m.point1_px.y, 1);
  const cv::Vec2d expected = pair.image2_from_image1 * p;
  return std::hypot(expected[0] - m.point2_px.x, expected[1] - m.point2_px.y);
}

double FractionWithin(const WarpedPair& pair, const std::vector<PointMatch>& matches) {
  int good = 0;
  for (const PointMatch& m : matches) good += WarpError(pair, m) <= kTruthTolerancePx;
  return matches.empty() ? 0.0 : static_cast<double>(good) / matches.size();
}

TEST(MatchFeatures, GmsInliersFollowAKnownWarp) {
  const WarpedPair pair = MakeWarpedPair({320, 320});
  const FeatureMatchResult result = MatchFeatures(FeatureMatchOptions(), pair.image1, pair.image2);
  ASSERT_TRUE(result.success) << result.message;
  EXPECT_GT(result.num_keypoints1, 1000);
  EXPECT_GE(result.num_gms_inliers, 300);
  EXPECT_LE(result.num_gms_inliers, result.num_putative);
  EXPECT_GE(FractionWithin(pair, result.matches), 0.98);
}

TEST(MatchFeatures, GmsRejectsInjectedRandomMatches) {
  const WarpedPair pair = MakeWarpedPair({320, 320});
  FeatureMatchOptions options;
  options.use_gms = false;
  const FeatureMatchResult putative = MatchFeatures(options, pair.image1, pair.image2);
  ASSERT_TRUE(putative.success) << putative.message;
  std::vector<PointMatch> matches = putative.matches;
  const size_t num_real = matches.size();
  const int num_injected = 500;
  cv::RNG rng(11);
  for (int i = 0; i < num_injected; ++i) {
    matches.push_back({{rng.uniform(0.0, 319.0), rng.uniform(0.0, 319.0)},
                       {rng.uniform(0.0, 319.0), rng.uniform(0.0, 319.0)}});
  }
  const GmsResult gms = FilterMatchesGms(GmsOptions(), {320, 320}, {320, 320}, matches);
  ASSERT_TRUE(gms.success) << gms.message;
  int injected_rejected = 0;
  std::vector<PointMatch> kept;
  for (size_t i = 0; i < matches.size(); ++i) {
    if (gms.is_inlier[i]) kept.push_back(matches[i]);
    if (i >= num_real && !gms.is_inlier[i]) ++injected_rejected;
  }
  EXPECT_GE(injected_rejected, 0.95 * num_injected);
  EXPECT_GE(FractionWithin(pair, kept), 0.98);
}

TEST(MatchFeatures, AcceptsColorImagesAndMasks) {
  const WarpedPair pair = MakeWarpedPair({320, 320});
  cv::Mat color1, color2;
  cv::cvtColor(pair.image1, color1, cv::COLOR_GRAY2BGR);
  cv::cvtColor(pair.image2, color2, cv::COLOR_GRAY2BGR);
  cv::Mat mask1 = cv::Mat::zeros(pair.image1.size(), CV_8U);
  mask1(cv::Rect(0, 0, 160, 320)).setTo(255);
  const FeatureMatchResult result = MatchFeatures(FeatureMatchOptions(), color1, color2, mask1);
  ASSERT_TRUE(result.success) << result.message;
  for (const PointMatch& m : result.matches) EXPECT_LT(m.point1_px.x, 160.0);
  EXPECT_GE(FractionWithin(pair, result.matches), 0.98);
}

TEST(MatchFeatures, FailsCleanlyOnEmptyAndTexturelessImages) {
  const FeatureMatchOptions options;
  EXPECT_FALSE(MatchFeatures(options, cv::Mat(), cv::Mat()).success);
  const cv::Mat flat(240, 320, CV_8U, cv::Scalar(128));
  const FeatureMatchResult result = MatchFeatures(options, flat, flat);
  EXPECT_FALSE(result.success);
  EXPECT_EQ(result.num_keypoints1, 0);
}

TEST(MatchFeatures, RejectsAMaskOfTheWrongSize) {
  const cv::Mat image = RandomTexture({100, 100}, 3);
  EXPECT_THROW(MatchFeatures(FeatureMatchOptions(), image, image, cv::Mat::ones(50, 50, CV_8U)),
               InputError);
}

}  // namespace
}  // namespace drogue
