#include "drogue/center/paper_center.h"

#include <gtest/gtest.h>

#include <cmath>

#include "drogue/center/methods.h"

namespace drogue {
namespace {

// A flat ring facing the rig (rectified frame: inner radius 40 mm, outer 100 mm, at
// 2000 mm), matched at every left pixel it covers, drawn bright on dark in both rectified
// ROIs: its image in each rectified camera is a circle around the image of its center, so
// the midpoint of the inner edges is that image in both, and eq. 2 as printed is the same
// half pixel off in both (its -1 term), which leaves the disparity exact.
constexpr double kInnerRadiusMm = 40, kOuterRadiusMm = 100;

// Stage 3 puts each edge on the sub-pixel gradient edge of the 4x4-supersampled step,
// ~0.1 px; the disparity of two such centers is good to ~0.2 px, which at 2000 mm
// (Z^2 / (f B) = 6.1 mm per px) is ~1.2 mm in depth and 0.1 mm across.
constexpr double kStage3Tolerance3dMm = 1.5;
// Stage 2 reads the edges off Gaussians fitted to the 2-px cells of each map; the right
// map's points fall into cells shifted by the fractional part of the disparity, up to a
// cell (2 px) apart from the left's: a disparity error up to ~1 px, 6 mm.
constexpr double kStage2Tolerance3dMm = 8;
// The left center alone (the 2D figure): after stage 3, the printed eq. 2's -0.5 px plus
// the edges' error on the ROI's midlines, which need not pass through the ring's center and
// then cross its edges obliquely; after stage 2, edges read off Gaussians fitted to the flat-topped bands
// of 2-px cells, a cell off.
constexpr double kStage3CenterTolerancePx = 0.9;
constexpr double kStage2CenterTolerancePx = 2.5;

struct Scene {
  StereoRig rig = PaperRig();
  Rectification rect = ComputeRectification(rig);
  cv::Vec3d center_rect_mm = {60, -30, 2000};
  cv::Mat left_raw, right_raw;  // unused by the paper methods, sized for the input
  RoiPair roi;
  DepthMapResult depth;

  CenterInput Input() const { return {rig, rect, left_raw, right_raw, {}, roi, depth}; }

  // Whether the ray of rectified pixel `px` of the camera at `origin_x_mm` meets the ring.
  bool OnRing(cv::Point2d px, double origin_x_mm) const {
    const double z = center_rect_mm[2];
    const double x = origin_x_mm + z * (px.x - rect.cx_px) / rect.focal_px - center_rect_mm[0];
    const double y = z * (px.y - rect.cy_px) / rect.focal_px - center_rect_mm[1];
    const double r = std::hypot(x, y);
    return r >= kInnerRadiusMm && r <= kOuterRadiusMm;
  }

  // The ring drawn over `roi_px` (rectified pixels of the camera at `origin_x_mm`), 4x4
  // supersampled: 200 on the ring, 50 elsewhere.
  cv::Mat Draw(cv::Rect roi_px, double origin_x_mm) const {
    cv::Mat image(roi_px.size(), CV_8UC1);
    for (int i = 0; i < image.rows; ++i) {
      for (int j = 0; j < image.cols; ++j) {
        int hits = 0;
        for (int a = 0; a < 4; ++a) {
          for (int b = 0; b < 4; ++b) {
            hits += OnRing({roi_px.x + j + (b - 1.5) / 4, roi_px.y + i + (a - 1.5) / 4},
                           origin_x_mm);
          }
        }
        image.at<uchar>(i, j) = cv::saturate_cast<uchar>(50 + 150.0 * hits / 16);
      }
    }
    return image;
  }

  // `right_row_offset_px` moves every match's right point down (rows that disagree).
  explicit Scene(double right_row_offset_px = 0) {
    left_raw = cv::Mat(rig.image_size, CV_8UC1, cv::Scalar(0));
    right_raw = left_raw;
    const double z = center_rect_mm[2];
    const cv::Point2d center_px(rect.focal_px * center_rect_mm[0] / z + rect.cx_px,
                                rect.focal_px * center_rect_mm[1] / z + rect.cy_px);
    const int half = static_cast<int>(rect.focal_px * kOuterRadiusMm / z) + 20;
    const double disparity_px = rect.DisparityAtDepth(z);
    roi.success = true;
    roi.left_roi_rect_px =
        cv::Rect(static_cast<int>(center_px.x) - half, static_cast<int>(center_px.y) - half,
                 2 * half + 1, 2 * half + 1);
    roi.right_roi_rect_px = roi.left_roi_rect_px - cv::Point(static_cast<int>(disparity_px) + 40, 0);
    roi.right_roi_rect_px.width += 80;
    roi.left = Draw(roi.left_roi_rect_px, 0);
    roi.right = Draw(roi.right_roi_rect_px, rect.baseline_mm);
    std::vector<RectifiedMatch> matches;
    for (int y = roi.left_roi_rect_px.y; y < roi.left_roi_rect_px.br().y; ++y) {
      for (int x = roi.left_roi_rect_px.x; x < roi.left_roi_rect_px.br().x; ++x) {
        if (OnRing({double(x), double(y)}, 0))
          matches.push_back({{double(x), double(y)}, {x - disparity_px, y + right_row_offset_px}});
      }
    }
    depth = BuildDepthMap(DepthMapOptions{}, rect, roi.left_roi_rect_px, cv::Mat(), matches);
  }

  cv::Point3d CenterInLeftMm() const { return cv::Point3d(rect.R1.t() * center_rect_mm); }
  cv::Point2d CenterInRawLeftPx() const {
    return ProjectToLeft(rig, {CenterInLeftMm()})[0];
  }
};

void ExpectThreeDPoint(const std::string& method, double tolerance_px, double tolerance_mm) {
  const Scene scene;
  ASSERT_TRUE(scene.depth.success) << scene.depth.message;
  const CenterResult r = CreateCenterEstimator(method, CenterOptions{})->Estimate(scene.Input());
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_NEAR(r.center_px.x, scene.CenterInRawLeftPx().x, tolerance_px) << method;
  EXPECT_NEAR(r.center_px.y, scene.CenterInRawLeftPx().y, tolerance_px) << method;
  ASSERT_TRUE(r.center_in_left_mm) << r.message;
  EXPECT_LT(cv::norm(*r.center_in_left_mm - scene.CenterInLeftMm()), tolerance_mm) << method;
}

TEST(PaperCenter, TriangulatesTheLeftAndRightCentersOfAFacingRingStage3) {
  for (const std::string method : {"paper", "paper-mirrored", "paper-midpoint"})
    ExpectThreeDPoint(method, kStage3CenterTolerancePx, kStage3Tolerance3dMm);
}

TEST(PaperCenter, TriangulatesTheLeftAndRightCentersOfAFacingRingStage2) {
  ExpectThreeDPoint("paper-eq2", kStage2CenterTolerancePx, kStage2Tolerance3dMm);
}

TEST(PaperCenter, GivesNoThreeDPointWhenTheLeftAndRightRowsDisagree) {
  const Scene scene(6);  // beyond max_row_disagreement_px = 3
  ASSERT_TRUE(scene.depth.success) << scene.depth.message;
  const CenterResult r = CreateCenterEstimator("paper", CenterOptions{})->Estimate(scene.Input());
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_FALSE(r.center_in_left_mm);
  EXPECT_FALSE(r.message.empty());
}

TEST(PaperCenter, FailsCleanlyWithoutADepthMap) {
  Scene scene;
  scene.depth = DepthMapResult{};
  const CenterResult r = CreateCenterEstimator("paper", CenterOptions{})->Estimate(scene.Input());
  EXPECT_FALSE(r.success);
  EXPECT_FALSE(r.message.empty());
}

}  // namespace
}  // namespace drogue
