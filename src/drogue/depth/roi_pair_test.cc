#include "drogue/depth/roi_pair.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

namespace drogue {
namespace {

// A 200 mm disc at depth z, its raw left box, and checks that the right ROI holds the
// right image of every point of the disc.
TEST(RoiPair, RightRoiContainsTheRightImageOfTheBoxedObjectAtEveryDepthOfTheRange) {
  const StereoRig rig = PaperRig();
  const Rectification rect = ComputeRectification(rig);
  const cv::Mat left(rig.image_size, CV_8UC1, cv::Scalar(0));
  const cv::Mat right(rig.image_size, CV_8UC1, cv::Scalar(0));
  const RoiPairOptions options;
  for (double z : {1200.0, 2000.0, 3800.0}) {
    std::vector<cv::Point3d> disc;
    for (int a = 0; a < 36; ++a) {
      disc.emplace_back(150 + 100 * std::cos(a * CV_PI / 18), -80 + 100 * std::sin(a * CV_PI / 18), z);
    }
    const auto left_px = ProjectToLeft(rig, disc);
    const cv::Rect2d box = cv::boundingRect(std::vector<cv::Point2f>(left_px.begin(), left_px.end()));
    const RoiPair roi = MakeRoiPair(options, rig, rect, left, right, box);
    ASSERT_TRUE(roi.success) << roi.message;
    EXPECT_EQ(roi.left.size(), roi.left_roi_rect_px.size());
    EXPECT_EQ(roi.right.size(), roi.right_roi_rect_px.size());
    const auto left_rect = RawToRectified(rig, rect, Camera::kLeft, left_px);
    const auto right_rect = RawToRectified(rig, rect, Camera::kRight, ProjectToRight(rig, disc));
    for (std::size_t i = 0; i < disc.size(); ++i) {
      EXPECT_TRUE(roi.left_roi_rect_px.contains(cv::Point(left_rect[i])));
      EXPECT_TRUE(roi.right_roi_rect_px.contains(cv::Point(right_rect[i])));
      const double d = left_rect[i].x - right_rect[i].x;
      EXPECT_GE(d, roi.min_disparity_px);
      EXPECT_LE(d, roi.max_disparity_px);
    }
  }
}

TEST(RoiPair, PrecomputedMapsGiveTheSamePixelsAsPerRoiMaps) {
  const StereoRig rig = PaperRig();
  const Rectification rect = ComputeRectification(rig);
  cv::Mat left(rig.image_size, CV_8UC1), right(rig.image_size, CV_8UC1);
  cv::randu(left, 0, 256);
  cv::GaussianBlur(left, left, cv::Size(), 3);  // smooth, as camera images are
  cv::flip(left, right, 1);
  const RectificationMaps maps = ComputeRectificationMaps(rig, rect);
  const cv::Rect2d box(700, 500, 380, 360);
  const RoiPair computed = MakeRoiPair(RoiPairOptions{}, rig, rect, left, right, box);
  const RoiPair mapped = MakeRoiPair(RoiPairOptions{}, rig, rect, left, right, box, &maps);
  ASSERT_TRUE(computed.success && mapped.success);
  EXPECT_EQ(mapped.left_roi_rect_px, computed.left_roi_rect_px);
  EXPECT_EQ(mapped.right_roi_rect_px, computed.right_roi_rect_px);
  // A map value on the other side of a 1/32 px step moves a pixel by at most one gray level.
  EXPECT_LE(cv::norm(mapped.left, computed.left, cv::NORM_INF), 1.0);
  EXPECT_LE(cv::norm(mapped.right, computed.right, cv::NORM_INF), 1.0);
}

TEST(RoiPair, TooSmallBoxFailsCleanly) {
  const StereoRig rig = PaperRig();
  const Rectification rect = ComputeRectification(rig);
  const cv::Mat image(rig.image_size, CV_8UC1, cv::Scalar(0));
  const RoiPair roi = MakeRoiPair(RoiPairOptions{}, rig, rect, image, image, {100, 100, 5, 40});
  EXPECT_FALSE(roi.success);
  EXPECT_FALSE(roi.message.empty());
}

}  // namespace
}  // namespace drogue
