#include "drogue/camera/rectification.h"

#include <gtest/gtest.h>

namespace drogue {
namespace {

// Points of a drogue-sized region at 1.5-4 m, over the whole field of view.
std::vector<cv::Point3d> KnownPoints() {
  std::vector<cv::Point3d> points;
  for (double z : {1500.0, 2000.0, 4000.0}) {
    for (double x = -0.3; x <= 0.31; x += 0.15) {
      for (double y = -0.2; y <= 0.21; y += 0.1) points.emplace_back(x * z, y * z, z);
    }
  }
  return points;
}

TEST(Rectification, RectifiedRowsOfProjectedPointsAgree) {
  const StereoRig rig = PaperRig();
  const Rectification rect = ComputeRectification(rig);
  const auto points = KnownPoints();
  const auto left = RawToRectified(rig, rect, Camera::kLeft, ProjectToLeft(rig, points));
  const auto right = RawToRectified(rig, rect, Camera::kRight, ProjectToRight(rig, points));
  for (std::size_t i = 0; i < points.size(); ++i) {
    EXPECT_NEAR(left[i].y, right[i].y, 1e-6);
    EXPECT_GT(left[i].x - right[i].x, 0);
  }
}

TEST(Rectification, TriangulationOfProjectedKnownPointsReturnsThemToOneNanometre) {
  const StereoRig rig = PaperRig();
  const Rectification rect = ComputeRectification(rig);
  const auto points = KnownPoints();
  const auto left = RawToRectified(rig, rect, Camera::kLeft, ProjectToLeft(rig, points));
  const auto right = RawToRectified(rig, rect, Camera::kRight, ProjectToRight(rig, points));
  constexpr double kToleranceMm = 1e-6;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const cv::Point3d back = TriangulateRectified(rect, left[i], left[i].x - right[i].x);
    EXPECT_NEAR(back.x, points[i].x, kToleranceMm);
    EXPECT_NEAR(back.y, points[i].y, kToleranceMm);
    EXPECT_NEAR(back.z, points[i].z, kToleranceMm);
  }
}

TEST(Rectification, RectifiedToRawInvertsRawToRectified) {
  const StereoRig rig = PaperRig();
  const Rectification rect = ComputeRectification(rig);
  const std::vector<cv::Point2d> raw = {{0, 0}, {967.5, 727.5}, {1935, 1455}, {1500.25, 100.75}};
  for (Camera camera : {Camera::kLeft, Camera::kRight}) {
    const auto back = RectifiedToRaw(rig, rect, camera, RawToRectified(rig, rect, camera, raw));
    for (std::size_t i = 0; i < raw.size(); ++i) {
      EXPECT_NEAR(back[i].x, raw[i].x, 1e-6);
      EXPECT_NEAR(back[i].y, raw[i].y, 1e-6);
    }
  }
}

TEST(Rectification, RemappedRoiSamplesTheRawImageAtTheRectifiedPositions) {
  const StereoRig rig = PaperRig();
  const Rectification rect = ComputeRectification(rig);
  // A raw image whose gray level is a linear ramp in u: the remapped value at a rectified
  // pixel must equal the raw u it maps to (up to the map's float precision).
  cv::Mat raw(rig.image_size, CV_32FC1);
  for (int v = 0; v < raw.rows; ++v) {
    for (int u = 0; u < raw.cols; ++u) raw.at<float>(v, u) = u * 0.1f;
  }
  const cv::Rect roi(800, 600, 40, 30);
  const cv::Mat out = RemapRectifiedRoi(raw, rig, rect, Camera::kLeft, roi);
  ASSERT_EQ(out.size(), roi.size());
  for (cv::Point p : {cv::Point(0, 0), cv::Point(39, 29), cv::Point(17, 11)}) {
    const auto raw_px = RectifiedToRaw(rig, rect, Camera::kLeft,
                                       {cv::Point2d(roi.x + p.x, roi.y + p.y)});
    EXPECT_NEAR(out.at<float>(p), raw_px[0].x * 0.1, 0.01);
  }
}

}  // namespace
}  // namespace drogue
