// The geometry behind the paper's eq. 2 (issue: "investigate eq. 2 against the ground
// truth"). A funnel-shaped drogue facing the rig, displaced laterally: along the image row
// through the coupling center, the ring between the rim circle (X1, X4) and the throat
// circle (X2, X3) is crossed twice. Edges are computed exactly from the projected circles
// (no matching noise), so the test isolates what each weighting of eq. 2 does.
//
// Finding (printed by this test, and stated in README.md): the coupling face lies in the
// plane of the throat circle, so the coupling's image is exactly the midpoint of the inner
// edges (a fronto-parallel circle images to a circle around the image of its center); the
// printed eq. 2 moves the center toward the thicker side by gap * (wR - wL) / (2 (wL + wR)),
// an error that grows linearly with the lateral offset (about 6 px at 200 mm and 12 px at
// 400 mm at 2 m), and the mirrored form errs by as much the other way.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "drogue/camera/stereo_rig.h"
#include "drogue/center/paper_eq2.h"

namespace drogue {
namespace {

constexpr double kRimRadiusMm = 100, kThroatRadiusMm = 30, kDepthMm = 120, kDistanceMm = 2000;

// Where the image of the circle of `radius` at depth z (facing the camera, center on the
// ray x = x0) crosses the image row v_row; pinhole with K = rig.K1, no distortion.
std::pair<double, double> RowCrossings(const cv::Matx33d& K, double x0_mm, double z_mm,
                                       double radius_mm, double v_row) {
  // A facing circle images to a circle: center (fx x0 / z + cx, cy), radius fx r / z
  // (y0 = 0, fx = fy here to 1e-4 relative, so use the exact ellipse with both).
  const double u0 = K(0, 0) * x0_mm / z_mm + K(0, 2), v0 = K(1, 2);
  const double a = K(0, 0) * radius_mm / z_mm, b = K(1, 1) * radius_mm / z_mm;
  const double dv = (v_row - v0) / b;
  const double half = a * std::sqrt(1 - dv * dv);
  return {u0 - half, u0 + half};
}

TEST(Eq2Geometry, MidpointIsExactAndPrintedWeightingErrsInProportionToTheOffset) {
  const cv::Matx33d K = PaperRig().K1;
  std::printf("offset_mm  truth_u     printed_err  mirrored_err  midpoint_err  (px)\n");
  double previous_error = 0;
  for (double x0 : {0.0, 200.0, 400.0}) {
    const double z_coupling = kDistanceMm + kDepthMm;
    const double truth_u = K(0, 0) * x0 / z_coupling + K(0, 2);
    const double v_row = K(1, 2);
    const auto rim = RowCrossings(K, x0, kDistanceMm, kRimRadiusMm, v_row);
    const auto throat = RowCrossings(K, x0, z_coupling, kThroatRadiusMm, v_row);
    // Edges relative to a box corner at u = 0 with grid factor 1 (px); eq. 2's -1/+1/+2
    // terms are then 1 px: subtract their effect by comparing with continuous weights too.
    const RingEdges edges{rim.first, throat.first, throat.second, rim.second};
    const double printed = PaperEq2(edges, 0, 1) - truth_u;
    const double mirrored = PaperEq2Mirrored(edges, 0, 1) - truth_u;
    const double midpoint = InnerMidpoint(edges, 0, 1) - truth_u;
    std::printf("%9.0f  %9.3f  %11.3f  %12.3f  %12.6f\n", x0, truth_u, printed, mirrored, midpoint);
    EXPECT_NEAR(midpoint, 0.0, 1e-9);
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
