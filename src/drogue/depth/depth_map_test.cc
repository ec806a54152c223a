#include "drogue/depth/depth_map.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "drogue/depth/segmentation.h"

namespace drogue {
namespace {

// Matches of known 3D points: a plane at 2000 mm (the drogue) plus background at 6000 mm.
std::vector<RectifiedMatch> MatchesOfPlaneAndBackground(const Rectification& rect,
                                                        const cv::Rect& roi) {
  std::vector<RectifiedMatch> matches;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(roi.x, roi.x + roi.width - 1);
  std::uniform_real_distribution<double> v(roi.y, roi.y + roi.height - 1);
  for (int i = 0; i < 300; ++i) {
    const double z = i < 200 ? 2000.0 : 6000.0;
    const cv::Point2d left(u(rng), v(rng));
    matches.push_back({left, {left.x - rect.DisparityAtDepth(z), left.y}});
  }
  return matches;
}

TEST(DepthMap, KeepsTheDroguesDepthAndDropsTheBackground) {
  const Rectification rect = ComputeRectification(PaperRig());
  const cv::Rect roi(900, 700, 101, 80);
  const DepthMapResult depth =
      BuildDepthMap(DepthMapOptions{}, rect, roi, cv::Mat(), MatchesOfPlaneAndBackground(rect, roi));
  ASSERT_TRUE(depth.success) << depth.message;
  EXPECT_EQ(depth.points.size(), 200u);
  EXPECT_EQ(depth.num_outside_gate, 100);
  EXPECT_EQ(depth.depth_mm.size(), cv::Size(51, 40));
  for (const StereoPoint& p : depth.points) {
    // The rectified Z is 2000 mm; the left-frame Z differs by the small rectifying rotation.
    const cv::Vec3d in_rect = rect.R1 * cv::Vec3d(p.point_in_left_mm);
    EXPECT_NEAR(in_rect[2], 2000.0, 1e-6);
  }
  double max_depth = 0;
  cv::minMaxLoc(depth.depth_mm, nullptr, &max_depth);
  EXPECT_LT(max_depth, 2100.0);
}

TEST(DepthMap, RightMapHoldsThePointsAtTheirRightPositionsOverTheShiftedWindow) {
  const Rectification rect = ComputeRectification(PaperRig());
  const cv::Rect roi(900, 700, 101, 80);
  const DepthMapResult depth =
      BuildDepthMap(DepthMapOptions{}, rect, roi, cv::Mat(), MatchesOfPlaneAndBackground(rect, roi));
  ASSERT_TRUE(depth.success) << depth.message;
  // All kept points are on the plane: their median disparity is the plane's.
  const int shift = static_cast<int>(std::lround(rect.DisparityAtDepth(2000)));
  EXPECT_EQ(depth.right_origin_px, depth.origin_px - cv::Point(shift, 0));
  EXPECT_EQ(depth.right_depth_mm.size(), depth.depth_mm.size());
  int right_points = 0;
  for (const StereoPoint& p : depth.points) {
    EXPECT_NEAR(p.left_rectified_px.x - p.right_rectified_px.x, p.disparity_px, 1e-9);
    const cv::Point local(static_cast<int>(std::lround(p.right_rectified_px.x)) - depth.right_origin_px.x,
                          static_cast<int>(std::lround(p.right_rectified_px.y)) - depth.right_origin_px.y);
    if (local.x < 0 || local.x >= roi.width + 1) continue;  // the window is 51 cells of 2 px
    ++right_points;
    EXPECT_NEAR(depth.right_depth_mm.at<double>(local.y / 2, local.x / 2), p.point_in_left_mm.z, 1.0);
  }
  // The shift rounds the disparity: at most the points of one column of the window drop out.
  EXPECT_GT(right_points, 190);
}

TEST(DepthMap, MatchesOutsideTheMaskGetNoDepth) {
  const Rectification rect = ComputeRectification(PaperRig());
  const cv::Rect roi(900, 700, 100, 80);
  cv::Mat mask(roi.size(), CV_8UC1, cv::Scalar(0));
  mask(cv::Rect(0, 0, 50, 80)).setTo(255);  // left half only
  const DepthMapResult depth =
      BuildDepthMap(DepthMapOptions{}, rect, roi, mask, MatchesOfPlaneAndBackground(rect, roi));
  ASSERT_TRUE(depth.success);
  for (const StereoPoint& p : depth.points) EXPECT_LT(p.left_rectified_px.x, roi.x + 50.5);
  EXPECT_GT(depth.num_outside_mask, 0);
}

TEST(DepthMap, TooFewMatchesFailsCleanly) {
  const Rectification rect = ComputeRectification(PaperRig());
  const DepthMapResult depth = BuildDepthMap(DepthMapOptions{}, rect, cv::Rect(0, 0, 50, 50),
                                             cv::Mat(), {{{10, 10}, {5, 10}}});
  EXPECT_FALSE(depth.success);
  EXPECT_FALSE(depth.message.empty());
}

TEST(Segmentation, BrightRingOnDarkBackgroundAndDarkCenterKeepsTheRing) {
  cv::Mat roi(100, 100, CV_8UC1, cv::Scalar(30));
  cv::circle(roi, {50, 50}, 45, cv::Scalar(200), cv::FILLED);
  cv::circle(roi, {50, 50}, 15, cv::Scalar(20), cv::FILLED);
  SegmentationOptions options;
  options.dilate_px = 0;
  const SegmentationResult seg = SegmentRingCone(options, roi);
  ASSERT_TRUE(seg.success);
  EXPECT_TRUE(seg.ring_is_bright);
  EXPECT_EQ(seg.mask.at<uchar>(50, 80), 255);  // on the ring
  EXPECT_EQ(seg.mask.at<uchar>(50, 50), 0);    // the dark center
  EXPECT_EQ(seg.mask.at<uchar>(2, 2), 0);      // the background corner
}

TEST(Segmentation, LeavesTheInputImageUntouched) {
  cv::Mat roi(60, 60, CV_8UC1, cv::Scalar(30));
  cv::circle(roi, {30, 30}, 25, cv::Scalar(200), cv::FILLED);
  const cv::Mat before = roi.clone();
  SegmentRingCone(SegmentationOptions{}, roi);
  EXPECT_EQ(cv::norm(roi, before, cv::NORM_INF), 0);
}

TEST(Segmentation, DarkRingOnBrightBackgroundIsFoundToo) {
  cv::Mat roi(100, 100, CV_8UC1, cv::Scalar(220));
  cv::circle(roi, {50, 50}, 45, cv::Scalar(40), cv::FILLED);
  cv::circle(roi, {50, 50}, 15, cv::Scalar(230), cv::FILLED);
  const SegmentationResult seg = SegmentRingCone(SegmentationOptions{}, roi);
  ASSERT_TRUE(seg.success);
  EXPECT_FALSE(seg.ring_is_bright);
  EXPECT_EQ(seg.mask.at<uchar>(50, 80), 255);
  EXPECT_EQ(seg.mask.at<uchar>(50, 50), 0);
}

}  // namespace
}  // namespace drogue
