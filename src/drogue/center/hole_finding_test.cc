#include "drogue/center/hole_finding.h"

#include <cmath>
#include <functional>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

namespace drogue {
namespace {

constexpr double kHoleRadiusPx = 20;
const cv::Point2d kHoleCenterPx(100.37, 96.81);

// An image of `gray(u, v)` anti-aliased by 8x8 supersampling of each pixel and blurred by a
// Gaussian of 1 px; CV_8U.
cv::Mat Render(cv::Size size, const std::function<double(double, double)>& gray) {
  constexpr int kSuper = 8;
  cv::Mat image(size, CV_64F);
  for (int v = 0; v < image.rows; ++v) {
    for (int u = 0; u < image.cols; ++u) {
      double sum = 0;
      for (int i = 0; i < kSuper; ++i)
        for (int j = 0; j < kSuper; ++j)
          sum += gray(u - 0.5 + (j + 0.5) / kSuper, v - 0.5 + (i + 0.5) / kSuper);
      image.at<double>(v, u) = sum / (kSuper * kSuper);
    }
  }
  cv::GaussianBlur(image, image, cv::Size(0, 0), 1.0);
  cv::Mat out;
  image.convertTo(out, CV_8U);
  return out;
}

bool InHole(double u, double v) {
  return std::hypot(u - kHoleCenterPx.x, v - kHoleCenterPx.y) <= kHoleRadiusPx;
}

// A dark hole (20) in a bright coupling (220) whose bore is lit on its left: the part of the
// hole outside a disc of 1.5 times its radius shifted right by 0.8 radii is gray (120), so
// the first dark-to-bright edge on 38% of the rays is the shadow's, not the rim's.
double LitBore(double u, double v) {
  if (!InHole(u, v)) return 220;
  return std::hypot(u - kHoleCenterPx.x - 0.8 * kHoleRadiusPx, v - kHoleCenterPx.y) <=
                 1.5 * kHoleRadiusPx
             ? 20
             : 120;
}

TEST(HoleFinding, RimOfAPartlyLitBore) {
  const cv::Mat image = Render(cv::Size(200, 190), LitBore);
  const HoleFindingOptions options;
  const ImageEllipse hole =
      FitHoleEllipse(options, image, kHoleCenterPx + cv::Point2d(4, -3), 40);
  ASSERT_TRUE(hole.success) << hole.message;
  EXPECT_NEAR(hole.ellipse.center_px.x, kHoleCenterPx.x, 0.1);
  EXPECT_NEAR(hole.ellipse.center_px.y, kHoleCenterPx.y, 0.1);
  EXPECT_NEAR(hole.ellipse.semi_axis1_px, kHoleRadiusPx, 0.2);
  EXPECT_NEAR(hole.ellipse.semi_axis2_px, kHoleRadiusPx, 0.2);
  EXPECT_GE(hole.inliers_px.size(), 0.8 * options.num_rays);

  // The first edges alone are pulled towards the shadow's edge.
  HoleFindingOptions first_edges = options;
  first_edges.ransac_iterations = 0;
  const ImageEllipse pulled =
      FitHoleEllipse(first_edges, image, kHoleCenterPx + cv::Point2d(4, -3), 40);
  ASSERT_TRUE(pulled.success);
  EXPECT_GT(cv::norm(pulled.ellipse.center_px - kHoleCenterPx), 0.5);
}

// FitHoleEllipseAtBestBlob among the image's dark blobs (at least `min_blobs`) gives the
// hole to 0.1 px, its radius to 0.2 px.
void ExpectTheHoleAmongItsBlobs(const cv::Mat& image, size_t min_blobs) {
  const HoleFindingOptions options;
  const std::vector<DarkBlob> blobs = FindDarkBlobs(options, image);
  ASSERT_GE(blobs.size(), min_blobs);
  const ImageEllipse hole =
      FitHoleEllipseAtBestBlob(options, image, blobs, HoleMaxRadiusPx(options, image.size()));
  ASSERT_TRUE(hole.success) << hole.message;
  EXPECT_NEAR(hole.ellipse.center_px.x, kHoleCenterPx.x, 0.1);
  EXPECT_NEAR(hole.ellipse.center_px.y, kHoleCenterPx.y, 0.1);
  EXPECT_NEAR(hole.ellipse.semi_axis1_px, kHoleRadiusPx, 0.2);
}

TEST(HoleFinding, TheLitHoleBeforeADarkBar) {
  // LitBore and a small dark bar (24 x 10 px, 20) on the coupling below it, as a gap between
  // ribs. Scored by their first edges (robust_blob_scores off), more of the lit hole's lie on
  // one ellipse than of the bar's, whose corners leave it; a robust selection fits the bar
  // as well, which is why stereo-model takes it only when the first hole fails.
  const auto gray = [](double u, double v) {
    return std::abs(u - kHoleCenterPx.x) <= 12 && std::abs(v - kHoleCenterPx.y - 50) <= 5
               ? 20.0
               : LitBore(u, v);
  };
  ExpectTheHoleAmongItsBlobs(Render(cv::Size(200, 190), gray), 2);
}

// A bright canopy (200) with two dark panels (10), quadrilaterals larger and darker around
// than the hole, and the hole (30) at the center of a coupling ring (230).
double Canopy(double u, double v) {
  const auto in_quad = [](double u, double v, double u0, double v0) {
    return u > u0 && u < u0 + 38 && v > v0 + 0.3 * (u - u0) && v < v0 + 34 + 0.2 * (u - u0);
  };
  if (InHole(u, v)) return 30;
  if (std::hypot(u - kHoleCenterPx.x, v - kHoleCenterPx.y) <= kHoleRadiusPx + 8) return 230;
  if (in_quad(u, v, 20, 20) || in_quad(u, v, 135, 120)) return 10;
  return 200;
}

TEST(HoleFinding, TheHoleAmongDarkPanels) {
  ExpectTheHoleAmongItsBlobs(Render(cv::Size(200, 190), Canopy), 1);
}

// A dark hole in a bright coupling, sharp and then blurred along u by 10 px (a box, as motion
// blur over the exposure).
TEST(HoleFinding, EdgeBlurAnisotropyIsMotionBlur) {
  const cv::Mat sharp =
      Render(cv::Size(200, 190), [](double u, double v) { return InHole(u, v) ? 20.0 : 220.0; });
  cv::Mat blurred;
  cv::blur(sharp, blurred, cv::Size(10, 1));
  const HoleFindingOptions options;
  const ImageEllipse sharp_hole = FitHoleEllipse(options, sharp, kHoleCenterPx, 40);
  const ImageEllipse blurred_hole = FitHoleEllipse(options, blurred, kHoleCenterPx, 40);
  ASSERT_TRUE(sharp_hole.success && blurred_hole.success);
  // A Gaussian blur of sigma 1 px: a width of sqrt(2 pi) = 2.5 px in every direction.
  EXPECT_LT(EdgeBlurAnisotropy(options, sharp, sharp_hole), 0.1);
  // Along u the width grows towards the box's 10 px (within the profile's +-6 px), across u
  // it stays 2.5 px: with w^2 of about 6 and 60-100 px^2, an anisotropy of 0.7-0.9.
  EXPECT_GT(EdgeBlurAnisotropy(options, blurred, blurred_hole), 0.5);
  // The blur stretches the ellipse along u.
  EXPECT_GT(std::abs(blurred_hole.ellipse.semi_axis1_px - blurred_hole.ellipse.semi_axis2_px), 0.3);
}

// A dark hole (20) in a bright coupling (220) with a lit strip of the bore's wall (120) 4 px
// wide inside the rim, on its lower 120 degrees.
double LitWallStrip(double u, double v) {
  if (!InHole(u, v)) return 220;
  const bool in_strip = std::hypot(u - kHoleCenterPx.x, v - kHoleCenterPx.y) > kHoleRadiusPx - 4 &&
                        v - kHoleCenterPx.y > 0.5 * kHoleRadiusPx;
  return in_strip ? 120 : 20;
}

TEST(HoleFinding, SharperFlankEdgesPutALitStripsEdgesBackOnTheRim) {
  const HoleFindingOptions options;
  // A plain hole's edges are all alike: none moves.
  const cv::Mat plain =
      Render(cv::Size(200, 190), [](double u, double v) { return InHole(u, v) ? 20.0 : 220.0; });
  const ImageEllipse plain_hole = FitHoleEllipse(options, plain, kHoleCenterPx, 40);
  ASSERT_TRUE(plain_hole.success);
  EXPECT_EQ(SharperFlankEdges(options, plain, plain_hole).moved, 0);
  // Defocused by another 1 px, the strip's two steps merge into one wide edge whose gradient
  // peak lies inside the rim, which moves the hole's center up by about 1 px. On their outer,
  // sharper flanks the edges are the rim's again.
  cv::Mat lit = Render(cv::Size(200, 190), LitWallStrip);
  cv::GaussianBlur(lit.clone(), lit, cv::Size(), 1.0);
  const ImageEllipse lit_hole = FitHoleEllipse(options, lit, kHoleCenterPx, 40);
  ASSERT_TRUE(lit_hole.success);
  const double vertex_error_px = lit_hole.ellipse.center_px.y - kHoleCenterPx.y;
  EXPECT_LT(vertex_error_px, -0.8);
  const FlankEdges flank = SharperFlankEdges(options, lit, lit_hole);
  const double strip_share = static_cast<double>(flank.moved) / lit_hole.inliers_px.size();
  EXPECT_GT(strip_share, 0.2);  // the strip is a third of the rim
  EXPECT_LT(strip_share, 0.45);
  const EllipseFitResult on_rim = FitEllipseToPoints(options.ellipse, flank.points_px);
  ASSERT_TRUE(on_rim.success);
  EXPECT_NEAR(on_rim.center_px.x, kHoleCenterPx.x, 0.05);
  EXPECT_LT(std::abs(on_rim.center_px.y - kHoleCenterPx.y), 0.25 * std::abs(vertex_error_px));
}

// The outline found is the circle of `radius_px` about `center_px`: its center to 0.1 px, its
// semi-axes to 0.5 px (an edge a few pixels outside the outline shifts the outline's edge
// under the blur by tenths of a pixel; on opposite sides alike, so the center stays).
void ExpectOutline(const ImageEllipse& outline, cv::Point2d center_px, double radius_px) {
  ASSERT_TRUE(outline.success) << outline.message;
  EXPECT_NEAR(outline.ellipse.center_px.x, center_px.x, 0.1);
  EXPECT_NEAR(outline.ellipse.center_px.y, center_px.y, 0.1);
  EXPECT_NEAR(outline.ellipse.semi_axis1_px, radius_px, 0.5);
  EXPECT_NEAR(outline.ellipse.semi_axis2_px, radius_px, 0.5);
}

// Whether `e` found a circle of `radius_px` (both semi-axes within 1 px).
bool FoundRadius(const ImageEllipse& e, double radius_px) {
  return e.success && std::abs(e.ellipse.semi_axis1_px - radius_px) < 1 &&
         std::abs(e.ellipse.semi_axis2_px - radius_px) < 1;
}

// A drogue whose outline (radius 68 px, a bright rim ring 230 from 58 px out) lies at 0.7
// of the ROI's half-size, off the ROI's center, on a background of vertical stripes (90 /
// 170, 12 px period) whose edges are as strong as the outline's: a detector box 30% too
// large.
const cv::Point2d kOutlineCenterPx(92.6, 101.3);
constexpr double kOutlineRadiusPx = 68;
double DrogueOnStripes(double u, double v) {
  const double r = std::hypot(u - kOutlineCenterPx.x, v - kOutlineCenterPx.y);
  if (r <= kOutlineRadiusPx - 10) return 60;
  if (r <= kOutlineRadiusPx) return 230;
  return std::fmod(u, 12.0) < 6 ? 90 : 170;
}

TEST(HoleFinding, OutlineInAnROIMuchLargerThanTheDrogue) {
  const cv::Mat image = Render(cv::Size(200, 190), DrogueOnStripes);
  const cv::Point2d roi_center((image.cols - 1) / 2.0, (image.rows - 1) / 2.0);
  const HoleFindingOptions options;
  ExpectOutline(FitOutlineEllipse(options, image, roi_center, image.size()), kOutlineCenterPx,
                kOutlineRadiusPx);

  // Expected at 0.92 of the ROI only, the search takes the stripes' edges.
  HoleFindingOptions one_size = options;
  one_size.outline_box_fractions = {0.92};
  EXPECT_FALSE(
      FoundRadius(FitOutlineEllipse(one_size, image, roi_center, image.size()), kOutlineRadiusPx));
}

// A drogue whose outline (radius 70, a light band 130 on a background of 100) is weaker
// than its inner ring's edges (a dark band 10 between radii 40 and 52): 30 gray levels
// against 120, a quarter of the ray's strongest edge.
constexpr double kWeakOutlineRadiusPx = 70;
const cv::Point2d kWeakOutlineCenterPx(99.6, 101.3);
double WeakOutline(double u, double v) {
  const double r = std::hypot(u - kWeakOutlineCenterPx.x, v - kWeakOutlineCenterPx.y);
  if (r > kWeakOutlineRadiusPx) return 100;
  return r >= 40 && r <= 52 ? 10 : 130;
}

TEST(HoleFinding, WeakOutlineNearAGivenEllipse) {
  const cv::Mat image = Render(cv::Size(200, 200), WeakOutline);
  EllipseFitResult near;  // 3 px off in position and size, as the other image's outline
  near.center_px = kWeakOutlineCenterPx + cv::Point2d(2, -2);
  near.semi_axis1_px = near.semi_axis2_px = kWeakOutlineRadiusPx + 3;
  const cv::Point2d roi_center((image.cols - 1) / 2.0, (image.rows - 1) / 2.0);
  const HoleFindingOptions options;
  ExpectOutline(FitOutlineEllipse(options, image, roi_center, image.size(), near),
                kWeakOutlineCenterPx, kWeakOutlineRadiusPx);

  // With the first search's fraction, the outline's edges are no candidates.
  HoleFindingOptions strict = options;
  strict.near_min_relative_strength = strict.min_relative_strength;
  EXPECT_FALSE(FoundRadius(FitOutlineEllipse(strict, image, roi_center, image.size(), near),
                           kWeakOutlineRadiusPx));
}

}  // namespace
}  // namespace drogue
