// The geometry behind the paper's eq. 2. A funnel-shaped drogue facing the rectified left
// camera (the image eq. 2 works in), displaced laterally: along the image row through the
// coupling center's image, the ring between the rim circle (X1, X4) and the throat circle
// (X2, X3) is crossed twice. The edges are where the images of the two 3D circles cross that
// row, found numerically (each circle's projection sampled densely, each crossing refined by
// bisection on the circle's angle): no matching noise and no assumption about where the
// edges lie, so the test isolates what each weighting of eq. 2 does.
//
// What it checks (the table it prints is README.md's "Eq. 2 against the geometry"): the
// coupling face lies in the plane of the throat circle, so the coupling's image is the
// midpoint of the inner edges (a fronto-parallel circle images to a circle around the image
// of its center); the printed eq. 2 moves the center toward the thicker side by
// gap * (wR - wL) / (2 (wL + wR)), an error that grows linearly with the lateral offset, and
// the mirrored form errs by as much the other way.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "drogue/camera/rectification.h"
#include "drogue/center/circle_fit_3d.h"
#include "drogue/center/paper_eq2.h"

namespace drogue {
namespace {

constexpr double kRimRadiusMm = 100, kThroatRadiusMm = 30, kDepthMm = 120, kDistanceMm = 2000;
// Bisection on the angle to double precision leaves the crossings exact to ~1e-12 px.
constexpr double kCrossingTolerancePx = 1e-9;

// The rectified left image of the point at angle `angle` on the circle of `radius_mm` around
// `center_rect_mm`, facing the camera (in the plane Z = const).
cv::Point2d ImageOfCirclePoint(const Rectification& rect, const cv::Vec3d& center_rect_mm,
                               double radius_mm, double angle) {
  const cv::Vec3d point =
      center_rect_mm + radius_mm * cv::Vec3d(std::cos(angle), std::sin(angle), 0);
  return ProjectRectified(rect, {0, 0, 0}, point);
}

// The columns where the circle's image crosses row v_row, left to right: the projection
// sampled at kSamples angles (none on a crossing of a circle centered on the row), each sign
// change of v - v_row bisected on the angle.
std::vector<double> RowCrossings(const Rectification& rect, const cv::Vec3d& center_rect_mm,
                                 double radius_mm, double v_row) {
  constexpr int kSamples = 3600;
  auto dv = [&](double angle) {
    return ImageOfCirclePoint(rect, center_rect_mm, radius_mm, angle).y - v_row;
  };
  std::vector<double> crossings;
  for (int i = 0; i < kSamples; ++i) {
    double a = 2 * CV_PI * (i + 0.5) / kSamples, b = 2 * CV_PI * (i + 1.5) / kSamples;
    if ((dv(a) < 0) == (dv(b) < 0)) continue;
    for (int step = 0; step < 100 && b - a > 1e-16; ++step) {
      const double middle = 0.5 * (a + b);
      ((dv(middle) < 0) == (dv(a) < 0) ? a : b) = middle;
    }
    crossings.push_back(ImageOfCirclePoint(rect, center_rect_mm, radius_mm, 0.5 * (a + b)).x);
  }
  std::sort(crossings.begin(), crossings.end());
  return crossings;
}

TEST(Eq2Geometry, MidpointIsExactAndPrintedWeightingErrsInProportionToTheOffset) {
  const Rectification rect = ComputeRectification(PaperRig());
  std::printf("offset_mm  truth_u     printed_err  mirrored_err  midpoint_err  (px)\n");
  double previous_error = 0;
  for (double x0 : {0.0, 200.0, 400.0}) {
    const cv::Vec3d rim_center(x0, 0, kDistanceMm), coupling(x0, 0, kDistanceMm + kDepthMm);
    const cv::Point2d truth = ProjectRectified(rect, {0, 0, 0}, coupling);
    const std::vector<double> rim = RowCrossings(rect, rim_center, kRimRadiusMm, truth.y);
    const std::vector<double> throat = RowCrossings(rect, coupling, kThroatRadiusMm, truth.y);
    ASSERT_EQ(rim.size(), 2u);
    ASSERT_EQ(throat.size(), 2u);
    // Edges relative to a box corner at u = 0 with grid factor 1 (px).
    const RingEdges edges{rim[0], throat[0], throat[1], rim[1]};
    const double printed = PaperEq2(edges, 0, 1) - truth.x;
    const double mirrored = PaperEq2Mirrored(edges, 0, 1) - truth.x;
    const double midpoint = InnerMidpoint(edges, 0, 1) - truth.x;
    std::printf("%9.0f  %9.3f  %11.3f  %12.3f  %12.6f\n", x0, truth.x, printed, mirrored, midpoint);
    EXPECT_NEAR(midpoint, 0.0, kCrossingTolerancePx);
    // The printed form's error beyond its constant offset at x0 = 0 grows with the offset.
    if (x0 == 0) {
      previous_error = printed;
    } else {
      EXPECT_GT(std::abs(printed - previous_error), 4.0 * x0 / 200.0);
      EXPECT_LT(std::abs(printed - previous_error), 8.0 * x0 / 200.0);
    }
    // Mirrored errs by as much the other way (about the constant offset of the -1 terms).
    EXPECT_NEAR((printed - previous_error) + (mirrored - previous_error), 0.0, 0.1);
  }
}

}  // namespace
}  // namespace drogue
