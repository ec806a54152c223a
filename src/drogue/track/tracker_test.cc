#include "drogue/track/tracker.h"

#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "drogue/util/error.h"

namespace drogue {
namespace {

const cv::Size kImageSize(960, 720);

// A fixed, seeded textured background (blurred uniform noise).
cv::Mat Background(uint64_t seed) {
  cv::Mat noise(kImageSize, CV_8UC1);
  cv::RNG rng(seed);
  rng.fill(noise, cv::RNG::UNIFORM, 40, 200);
  cv::GaussianBlur(noise, noise, {0, 0}, 3);
  return noise;
}

// The background with a drogue-like ring of outer radius `radius_px` centered at
// `center_px`: a dark rim with 12 bright radial stripes around a mid-gray hole with a
// bright coupling.
cv::Mat Frame(const cv::Mat& background, cv::Point2d center_px, double radius_px) {
  cv::Mat image = background.clone();
  constexpr int kShift = 4;  // sub-pixel drawing, 1/16 px
  const cv::Point c(cvRound(center_px.x * 16), cvRound(center_px.y * 16));
  const auto r = [](double px) { return cvRound(px * 16); };
  cv::circle(image, c, r(radius_px), 30, cv::FILLED, cv::LINE_AA, kShift);
  for (int k = 0; k < 12; k += 2) {
    cv::ellipse(image, c, {r(radius_px), r(radius_px)}, 0, k * 30, k * 30 + 30, 220,
                cv::FILLED, cv::LINE_AA, kShift);
  }
  cv::circle(image, c, r(0.7 * radius_px), 120, cv::FILLED, cv::LINE_AA, kShift);
  cv::circle(image, c, r(0.2 * radius_px), 240, cv::FILLED, cv::LINE_AA, kShift);
  return image;
}

cv::Rect2d BoxOf(cv::Point2d center_px, double radius_px) {
  return {center_px.x - radius_px, center_px.y - radius_px, 2 * radius_px, 2 * radius_px};
}

cv::Point2d Center(const cv::Rect2d& box) {
  return {box.x + box.width / 2, box.y + box.height / 2};
}

TEST(DrogueTracker, FollowsAMovingTexturedRingWithinAFewPixels) {
  const cv::Mat background = Background(1);
  constexpr double kRadiusPx = 130;  // box 260 px: eq. 1 gives scale 2
  constexpr double kTolerancePx = 3;
  cv::Point2d center(300, 300);
  DrogueTracker tracker({});
  tracker.Init(Frame(background, center, kRadiusPx), BoxOf(center, kRadiusPx));
  EXPECT_EQ(tracker.resize_scale(), 2);
  for (int frame = 1; frame <= 30; ++frame) {
    center += cv::Point2d(7.3, 4.1 * std::sin(frame * 0.3));
    const TrackResult result = tracker.Update(Frame(background, center, kRadiusPx));
    ASSERT_TRUE(result.success) << "frame " << frame << ": " << result.message;
    EXPECT_LT(cv::norm(Center(result.box_full_px) - center), kTolerancePx) << "frame " << frame;
    EXPECT_GT(result.confidence, 0.5);
  }
}

TEST(DrogueTracker, FollowsAScaleChangeWhenCorrectedWithTheTrueSize) {
  const cv::Mat background = Background(2);
  constexpr double kToleranceRelative = 0.02;
  constexpr double kTolerancePx = 4;
  cv::Point2d center(480, 360);
  double radius = 90;  // box 180 px: scale 1; grows to > 200 px: scale 2
  DrogueTracker tracker({});
  tracker.Init(Frame(background, center, radius), BoxOf(center, radius));
  EXPECT_EQ(tracker.resize_scale(), 1);
  int reinitializations = 0;
  for (int frame = 1; frame <= 25; ++frame) {
    center += cv::Point2d(-3, 2);
    radius *= 1.03;
    const TrackResult result = tracker.Update(Frame(background, center, radius));
    ASSERT_TRUE(result.success) << "frame " << frame << ": " << result.message;
    EXPECT_LT(cv::norm(Center(result.box_full_px) - center), kTolerancePx) << "frame " << frame;
    const CorrectResult corrected = tracker.Correct(BoxOf(center, radius));
    ASSERT_TRUE(corrected.accepted) << corrected.message;
    reinitializations += corrected.reinitialized;
    EXPECT_NEAR(tracker.box_full_px().width, 2 * radius, kToleranceRelative * 2 * radius);
  }
  EXPECT_GT(reinitializations, 0);
  EXPECT_EQ(tracker.resize_scale(), 2);  // radius 94 -> 189: box width crossed 200 px
}

TEST(DrogueTracker, ReportsFailureWithinAFewFramesWhenTheTargetDisappears) {
  const cv::Mat background = Background(3);
  constexpr int kMaxFramesToNotice = 3;
  for (const bool blank : {true, false}) {  // blank frames, then background without drogue
    cv::Point2d center(400, 350);
    DrogueTracker tracker({});
    tracker.Init(Frame(background, center, 120), BoxOf(center, 120));
    for (int frame = 1; frame <= 5; ++frame) {
      center += cv::Point2d(4, 0);
      ASSERT_TRUE(tracker.Update(Frame(background, center, 120)).success);
    }
    const cv::Mat empty = blank ? cv::Mat(kImageSize, CV_8UC1, cv::Scalar(128)) : background;
    int frames_to_notice = 0;
    while (tracker.Update(empty).success && frames_to_notice < 100) ++frames_to_notice;
    EXPECT_LT(frames_to_notice, kMaxFramesToNotice) << (blank ? "blank" : "background");
    EXPECT_FALSE(tracker.tracking());
    EXPECT_FALSE(tracker.Update(Frame(background, center, 120)).success);  // stays lost
  }
}

TEST(DrogueTracker, RejectsBadBoxesAndUpdatesBeforeInit) {
  const cv::Mat background = Background(4);
  DrogueTracker tracker({});
  EXPECT_FALSE(tracker.Update(background).success);
  EXPECT_THROW(tracker.Init(background, cv::Rect2d(10, 10, 8, 8)), InputError);  // too small
  EXPECT_THROW(tracker.Init(background, cv::Rect2d(2000, 10, 100, 100)), InputError);
  EXPECT_THROW(tracker.Init(background, cv::Rect2d(0, 0, 950, 700)), InputError);  // too large
  const cv::Point2d center(400, 350);
  tracker.Init(Frame(background, center, 100), BoxOf(center, 100));
  EXPECT_FALSE(tracker.Correct(BoxOf(center, 200)).accepted);  // size doubled
  EXPECT_TRUE(tracker.Correct(BoxOf(center, 101)).accepted);
  tracker.MarkLost();
  EXPECT_FALSE(tracker.Update(Frame(background, center, 100)).success);
  TrackerOptions bad;
  bad.interp_factor = 2;
  EXPECT_THROW(DrogueTracker{bad}, InputError);
}

}  // namespace
}  // namespace drogue
