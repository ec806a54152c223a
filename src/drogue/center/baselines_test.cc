#include "drogue/center/baselines.h"

#include <gtest/gtest.h>

#include "drogue/sim/renderer.h"

namespace drogue {
namespace {

// The ellipse is fitted to sub-pixel edge points of the outline in the raw image; its
// bounding box's sides are the ellipse's extremes, within a pixel of the projected outline's
// (the image of a circle is an ellipse up to the lens distortion). The background is flat:
// the baseline takes the outermost strong edge of each ray, which on a textured background
// is often the background's, beyond the outline (a limit of the baseline, its box and its
// center alike).
constexpr double kOutlineBoxTolerancePx = 1.0;

TEST(EllipseBaseline, MeasuresTheOutlineBoxOfARender) {
  const StereoRig rig = PaperRig();
  const Rectification rect = ComputeRectification(rig);
  Background flat;
  flat.texture = cv::Mat(64, 64, CV_32FC1, 60.0);
  const StereoFrame frame = RenderStereo(RenderOptions{}, rig, DrogueModel{},
                                         FacingPose({-150, 100, 2000}, 10, 0, 0), flat);
  const cv::Rect2d& truth = frame.box_left_px;  // sim ProjectDrogueBoxes
  const cv::Rect2d box(truth.x - 10, truth.y - 10, truth.width + 20, truth.height + 20);
  const RoiPair roi;
  const DepthMapResult depth;
  const CenterInput input{rig, rect, frame.left, frame.right, box, roi, depth};
  const CenterResult r = EllipseCenterEstimator(EllipseCenterOptions{}).Estimate(input);
  ASSERT_TRUE(r.success) << r.message;
  ASSERT_TRUE(r.outline_box_px);
  EXPECT_NEAR(r.outline_box_px->x, truth.x, kOutlineBoxTolerancePx);
  EXPECT_NEAR(r.outline_box_px->y, truth.y, kOutlineBoxTolerancePx);
  EXPECT_NEAR(r.outline_box_px->br().x, truth.br().x, kOutlineBoxTolerancePx);
  EXPECT_NEAR(r.outline_box_px->br().y, truth.br().y, kOutlineBoxTolerancePx);
}

}  // namespace
}  // namespace drogue
