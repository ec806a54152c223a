#include "drogue/sim/stage_truth.h"

#include <gtest/gtest.h>

#include "drogue/camera/stereo_rig.h"

namespace drogue {
namespace {

constexpr double kEdgeProbePx = 0.02;  // how far on each side of an edge the labels are read
constexpr double kDepthToleranceMm = 1e-6;

TEST(StageTruth, RingEdgesSeparateTheLabelsOnAnOffAxisRow) {
  const StereoRig rig = PaperRig();
  const Rectification rect = ComputeRectification(rig);
  const DrogueModel model;
  const DroguePose pose = FacingPose({200, -100, 1900});
  const cv::Point2d center = TrueCenterRectifiedPx(rect, model, pose);
  for (const MidlineAxis axis : {MidlineAxis::kHorizontal, MidlineAxis::kVertical}) {
    const bool horizontal = axis == MidlineAxis::kHorizontal;
    const double line = horizontal ? center.y : center.x;
    const auto edges = TrueRingEdgesPx(rect, model, pose, axis, line);
    ASSERT_TRUE(edges.has_value());
    auto label = [&](double along) {
      const cv::Point2d px = horizontal ? cv::Point2d(along, line) : cv::Point2d(line, along);
      return TruthAtRectifiedLeftPx(rect, model, pose, px).label;
    };
    const auto [x1, x2, x3, x4] = *edges;
    EXPECT_EQ(label(x1 - kEdgeProbePx), SurfaceLabel::kRim);
    EXPECT_EQ(label(x1 + kEdgeProbePx), SurfaceLabel::kWall);
    EXPECT_EQ(label(x2 - kEdgeProbePx), SurfaceLabel::kWall);
    EXPECT_EQ(label(x2 + kEdgeProbePx), SurfaceLabel::kCoupling);
    EXPECT_EQ(label(x3 - kEdgeProbePx), SurfaceLabel::kCoupling);
    EXPECT_EQ(label(x3 + kEdgeProbePx), SurfaceLabel::kWall);
    EXPECT_EQ(label(x4 - kEdgeProbePx), SurfaceLabel::kWall);
    EXPECT_EQ(label(x4 + kEdgeProbePx), SurfaceLabel::kRim);
  }
}

TEST(StageTruth, DepthAndDisparityTriangulateBackToTheHit) {
  const StereoRig rig = PaperRig();
  const Rectification rect = ComputeRectification(rig);
  const DrogueModel model;
  const DroguePose pose = FacingPose({-150, 80, 2050});
  const cv::Point2d center = TrueCenterRectifiedPx(rect, model, pose);
  const PixelTruth hole = TruthAtRectifiedLeftPx(rect, model, pose, center);
  EXPECT_EQ(hole.label, SurfaceLabel::kHole);
  EXPECT_NEAR(hole.depth_mm, 2050 + model.depth_mm, kDepthToleranceMm);
  for (const cv::Point2d offset : {cv::Point2d(0, 0), cv::Point2d(60, 10), cv::Point2d(-150, 0)}) {
    const PixelTruth t = TruthAtRectifiedLeftPx(rect, model, pose, center + offset);
    ASSERT_NE(t.label, SurfaceLabel::kBackground);
    EXPECT_NEAR(TriangulateRectified(rect, center + offset, t.disparity_px).z, t.depth_mm,
                kDepthToleranceMm);
  }
  EXPECT_EQ(TruthAtRectifiedLeftPx(rect, model, pose, center + cv::Point2d(400, 0)).label,
            SurfaceLabel::kBackground);
}

}  // namespace
}  // namespace drogue
