#include "drogue/match/gms.h"

#include <cmath>

#include <gtest/gtest.h>

namespace drogue {
namespace {

constexpr double kTruthTolerancePx = 2.0;  // a kept match this close to the true motion is true

// Matches of an image of `size1` into a second image: `num_true` points moved by `motion`
// (plus 0.5 px noise) and `num_random` matches to random points of an image of `size2`.
// Returns the matches, true ones first.
template <typename Motion>
std::vector<PointMatch> SyntheticMatches(cv::Size size1, cv::Size size2, int num_true,
                                         int num_random, Motion motion, uint64_t seed) {
  cv::RNG rng(seed);
  std::vector<PointMatch> matches;
  while (static_cast<int>(matches.size()) < num_true) {
    const cv::Point2d p1(rng.uniform(0.0, size1.width - 1.0), rng.uniform(0.0, size1.height - 1.0));
    const cv::Point2d p2 = motion(p1) + cv::Point2d(rng.gaussian(0.5), rng.gaussian(0.5));
    if (p2.x < 0 || p2.y < 0 || p2.x > size2.width - 1 || p2.y > size2.height - 1) continue;
    matches.push_back({p1, p2});
  }
  for (int i = 0; i < num_random; ++i) {
    matches.push_back(
        {{rng.uniform(0.0, size1.width - 1.0), rng.uniform(0.0, size1.height - 1.0)},
         {rng.uniform(0.0, size2.width - 1.0), rng.uniform(0.0, size2.height - 1.0)}});
  }
  return matches;
}

// A rotation by `degrees` about the image center followed by a shift.
cv::Point2d RotateAndShift(cv::Point2d p, cv::Size size, double degrees, cv::Point2d shift) {
  const double a = degrees * CV_PI / 180;
  const cv::Point2d c((size.width - 1) / 2.0, (size.height - 1) / 2.0);
  const cv::Point2d q = p - c;
  return c +
         cv::Point2d(std::cos(a) * q.x - std::sin(a) * q.y, std::sin(a) * q.x + std::cos(a) * q.y) +
         shift;
}

struct Tally {
  int true_kept = 0;
  int random_rejected = 0;
  int kept = 0;
};

Tally Count(const GmsResult& result, int num_true) {
  Tally tally;
  for (size_t i = 0; i < result.is_inlier.size(); ++i) {
    const bool is_true = static_cast<int>(i) < num_true;
    tally.kept += result.is_inlier[i];
    tally.true_kept += is_true && result.is_inlier[i];
    tally.random_rejected += !is_true && !result.is_inlier[i];
  }
  return tally;
}

TEST(Gms, KeepsSmoothMotionAndRejectsRandomMatches) {
  const cv::Size size(640, 480);
  const int num_true = 2000, num_random = 2000;
  const auto matches = SyntheticMatches(
      size, size, num_true, num_random,
      [&](cv::Point2d p) {
        return RotateAndShift(p, size, 10.0, {15, -8});
      },
      1);
  const GmsResult result = FilterMatchesGms(GmsOptions(), size, size, matches);
  ASSERT_TRUE(result.success) << result.message;
  const Tally tally = Count(result, num_true);
  EXPECT_GE(tally.true_kept, 0.90 * num_true);
  EXPECT_GE(tally.random_rejected, 0.95 * num_random);
  EXPECT_GE(tally.true_kept, 0.98 * tally.kept);
}

TEST(Gms, RecoversAQuarterTurnOnlyWithRotationPatterns) {
  const cv::Size size1(640, 480), size2(480, 640);
  const int num_true = 2000, num_random = 1000;
  // Image 2 is image 1 turned by 90 degrees clockwise.
  const auto matches = SyntheticMatches(
      size1, size2, num_true, num_random,
      [&](cv::Point2d p) { return cv::Point2d(size1.height - 1 - p.y, p.x); }, 2);
  GmsOptions options;
  const GmsResult with_rotation = FilterMatchesGms(options, size1, size2, matches);
  ASSERT_TRUE(with_rotation.success) << with_rotation.message;
  EXPECT_EQ(with_rotation.rotation_steps, 2);  // two 45-degree steps of the ring
  const Tally tally = Count(with_rotation, num_true);
  EXPECT_GE(tally.true_kept, 0.90 * num_true);
  EXPECT_GE(tally.random_rejected, 0.95 * num_random);

  options.with_rotation = false;
  const GmsResult without = FilterMatchesGms(options, size1, size2, matches);
  EXPECT_LT(Count(without, num_true).true_kept, 0.2 * num_true);
}

TEST(Gms, RecoversAZoomWithScalePatterns) {
  const cv::Size size(640, 480);
  const int num_true = 2000, num_random = 1000;
  // Image 2 shows the center half of image 1 at twice the size.
  const auto matches = SyntheticMatches(
      size, size, num_true, num_random,
      [&](cv::Point2d p) {
        return cv::Point2d(2 * (p.x - size.width / 4.0), 2 * (p.y - size.height / 4.0));
      },
      3);
  GmsOptions options;
  options.with_scale = true;
  const GmsResult result = FilterMatchesGms(options, size, size, matches);
  ASSERT_TRUE(result.success) << result.message;
  EXPECT_DOUBLE_EQ(result.scale, 0.5);  // image-2 cells twice as large
  const Tally tally = Count(result, num_true);
  EXPECT_GE(tally.true_kept, 0.90 * num_true);
  EXPECT_GE(tally.true_kept, 0.98 * tally.kept);
}

TEST(Gms, RejectsAlmostAllOfPurelyRandomMatches) {
  const cv::Size size(640, 480);
  const auto matches = SyntheticMatches(
      size, size, 0, 3000, [](cv::Point2d p) { return p; }, 4);
  const GmsResult result = FilterMatchesGms(GmsOptions(), size, size, matches);
  EXPECT_LE(result.num_inliers, 0.02 * 3000);
}

TEST(Gms, FailsCleanlyWithoutMatches) {
  const GmsResult result = FilterMatchesGms(GmsOptions(), {640, 480}, {640, 480}, {});
  EXPECT_FALSE(result.success);
  EXPECT_EQ(result.num_inliers, 0);
}

}  // namespace
}  // namespace drogue
