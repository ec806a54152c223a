#include "drogue/center/baselines.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

namespace drogue {
namespace {

// The box's middle is arithmetic on its corners.
constexpr double kBoxTolerancePx = 1e-12;
// A filled ellipse drawn anti-aliased (OpenCV's polygon of ~1 deg steps, 1/16 px vertices)
// and blurred by 1 px: its edge points lie within ~0.1 px of the true ellipse, and the
// center of a fit to ~90 of them within a few hundredths.
constexpr double kDrawnEllipseTolerancePx = 0.05;

// Everything an estimator may read besides the images and the box.
struct Scene {
  StereoRig rig = PaperRig();
  Rectification rect = ComputeRectification(rig);
  RoiPair roi;
  DepthMapResult depth;
  cv::Mat left, right;

  CenterInput Input(const cv::Rect2d& box) const { return {rig, rect, left, right, box, roi, depth}; }
};

TEST(BoxCenter, IsTheMiddleOfTheBoxInPixelCenters) {
  Scene scene;
  // Columns 100..300 and rows 50..150: the middle pixel is (200, 100).
  const CenterResult r = BoxCenterEstimator().Estimate(scene.Input({100, 50, 201, 101}));
  ASSERT_TRUE(r.success);
  EXPECT_NEAR(r.center_px.x, 200, kBoxTolerancePx);
  EXPECT_NEAR(r.center_px.y, 100, kBoxTolerancePx);
}

// A bright tilted ellipse (the drogue's rim against a dark sky) centered at `center_px`.
cv::Mat DrawnEllipse(cv::Point2d center_px, cv::Size2d semi_axes_px, double angle_deg) {
  cv::Mat image(480, 640, CV_8UC1, cv::Scalar(40));
  constexpr int kShift = 4;  // sub-pixel coordinates in 1/16 px
  const auto fixed = [](double v) { return static_cast<int>(std::lround(v * (1 << kShift))); };
  cv::ellipse(image, cv::Point(fixed(center_px.x), fixed(center_px.y)),
              cv::Size(fixed(semi_axes_px.width), fixed(semi_axes_px.height)), angle_deg, 0, 360,
              cv::Scalar(200), cv::FILLED, cv::LINE_AA, kShift);
  cv::GaussianBlur(image, image, cv::Size(), 1.0);
  return image;
}

TEST(EllipseCenter, RecoversTheCenterOfADrawnEllipse) {
  const cv::Point2d truth(321.3125, 240.6875);  // on the 1/16 px grid of the drawing
  Scene scene;
  scene.left = DrawnEllipse(truth, {120, 90}, 20);
  // The box around the drogue a detector would give: the ellipse's bounding box.
  const cv::Rect2d box(truth.x - 117, truth.y - 94, 235, 189);
  const CenterResult r =
      EllipseCenterEstimator(EllipseCenterOptions{}).Estimate(scene.Input(box));
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_NEAR(r.center_px.x, truth.x, kDrawnEllipseTolerancePx);
  EXPECT_NEAR(r.center_px.y, truth.y, kDrawnEllipseTolerancePx);
  EXPECT_GT(r.confidence, 0.9);
}

TEST(EllipseCenter, FailsCleanlyOnAnImageWithoutEdges) {
  Scene scene;
  scene.left = cv::Mat(480, 640, CV_8UC1, cv::Scalar(90));
  const CenterResult r =
      EllipseCenterEstimator(EllipseCenterOptions{}).Estimate(scene.Input({200, 150, 240, 180}));
  EXPECT_FALSE(r.success);
  EXPECT_FALSE(r.message.empty());
}

}  // namespace
}  // namespace drogue
