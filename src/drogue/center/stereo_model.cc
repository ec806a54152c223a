#include "drogue/center/stereo_model.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "drogue/match/row_zncc.h"
#include "drogue/util/error.h"
#include "drogue/util/image.h"

namespace drogue {
namespace {

// MatchAlongRows coarse to fine: the whole range with both images reduced by 2, then a few
// columns around that at full resolution; the whole range at full resolution when the fine
// peak is at the window's edge (the coarse peak was elsewhere) or the patch is small.
std::optional<RowMatch> MatchAlongRowsCoarseToFine(const cv::Mat& patch, const cv::Mat& search,
                                                   int first_px, int last_px) {
  constexpr int kMinCoarsePatchPx = 13;
  constexpr int kFineHalfWidthPx = 3;
  if (patch.cols < kMinCoarsePatchPx || patch.rows < kMinCoarsePatchPx)
    return MatchAlongRows(patch, search, first_px, last_px);
  // Full-resolution offset of the reduced template's center from the patch's, px.
  const cv::Mat reduced_patch = ReduceImage(patch, 2);
  const double offset_px = patch.cols / 2 - (2 * (reduced_patch.cols / 2) + 0.5);
  const std::optional<RowMatch> coarse = MatchAlongRows(
      reduced_patch, ReduceImage(search.rowRange(0, patch.rows), 2),
      static_cast<int>(std::floor((first_px - offset_px - 0.5) / 2)),
      static_cast<int>(std::ceil((last_px - offset_px - 0.5) / 2)));
  if (coarse) {
    const int guess = static_cast<int>(std::lround(2 * coarse->column_px + 0.5 + offset_px));
    const int first = std::max(first_px, guess - kFineHalfWidthPx);
    const int last = std::min(last_px, guess + kFineHalfWidthPx);
    const std::optional<RowMatch> fine = MatchAlongRows(patch, search, first, last);
    if (fine && (fine->column_px > first + 0.5 || first == first_px) &&
        (fine->column_px < last - 0.5 || last == last_px)) {
      return fine;
    }
  }
  return MatchAlongRows(patch, search, first_px, last_px);
}

// Worst distance of the fitted circle's image in one camera to that image's ellipse, px.
double CircleToEllipsePx(const Rectification& rect, const CircleFit3d& circle,
                         const cv::Vec3d& origin_rect_mm, const EllipseFitResult& ellipse_rect) {
  double worst = 0;
  for (const cv::Vec3d& p : CirclePoints(circle, 36)) {
    worst =
        std::max(worst, SampsonDistance(ellipse_rect, ProjectRectified(rect, origin_rect_mm, p)));
  }
  return worst;
}

// The box of the circle's image in the raw left image: the extremes of 360 projected points
// (off by at most r (1 - cos 0.5 deg), 0.01 px for a 250 px radius).
cv::Rect2d RawLeftBoxOfCircle(const StereoRig& rig, const Rectification& rect,
                              const CircleFit3d& circle) {
  std::vector<cv::Point3d> points_in_left;
  for (const cv::Vec3d& p : CirclePoints(circle, 360)) points_in_left.emplace_back(rect.R1.t() * p);
  return BoundingBoxPx(ProjectToLeft(rig, points_in_left));
}

// Shifts ROI-pixel points to rectified pixels of the whole image.
std::vector<cv::Point2d> Shifted(const std::vector<cv::Point2d>& points, cv::Point2d offset) {
  std::vector<cv::Point2d> out;
  for (const cv::Point2d& p : points) out.push_back(p + offset);
  return out;
}

// The 3D circle of two image ellipses (ROI pixels), started from their triangulation.
CircleFit3d FitStereoCircle(const StereoModelOptions& options, const Rectification& rect,
                            const RoiPair& roi, const ImageEllipse& left,
                            const ImageEllipse& right,
                            const std::optional<cv::Vec3d>& axis_point_rect_mm = std::nullopt) {
  const cv::Point2d left_offset = roi.left_roi_rect_px.tl(),
                    right_offset = roi.right_roi_rect_px.tl();
  const cv::Point2d left_center = left.ellipse.center_px + left_offset;
  const cv::Point2d right_center = right.ellipse.center_px + right_offset;
  const double disparity_px = left_center.x - right_center.x;
  if (!(disparity_px > 0)) {
    CircleFit3d out;
    out.message = "non-positive disparity";
    return out;
  }
  const double z_mm = rect.DepthAtDisparity(disparity_px);
  const double y_px = 0.5 * (left_center.y + right_center.y);
  const cv::Vec3d initial_center(z_mm * (left_center.x - rect.cx_px) / rect.focal_px,
                                 z_mm * (y_px - rect.cy_px) / rect.focal_px, z_mm);
  const double semi_axes_px = 0.25 * (left.ellipse.semi_axis1_px + left.ellipse.semi_axis2_px +
                                      right.ellipse.semi_axis1_px + right.ellipse.semi_axis2_px);
  return FitCircle3d(options.circle_fit, rect, Shifted(left.inliers_px, left_offset),
                     Shifted(right.inliers_px, right_offset), initial_center,
                     semi_axes_px * z_mm / rect.focal_px, axis_point_rect_mm);
}

// Right ROI column of a left ROI column at disparity d is x + ShiftPx(roi) - d.
double ShiftPx(const RoiPair& roi) { return roi.left_roi_rect_px.x - roi.right_roi_rect_px.x; }

// Step 2's start: the left hole's center shifted by the disparity of the ZNCC match of a
// patch around it along its rows in the right ROI; nullopt with `why` when there is none.
std::optional<cv::Point2d> RightHoleGuess(const StereoModelOptions& options, const RoiPair& roi,
                                          const EllipseFitResult& left, std::string& why) {
  const cv::Point2d left_hole = left.center_px;
  const int half = std::max(3, static_cast<int>(std::lround(options.patch_half_size_factor *
                                                            std::max(left.semi_axis1_px,
                                                                     left.semi_axis2_px))));
  const cv::Point patch_center(static_cast<int>(std::lround(left_hole.x)),
                               static_cast<int>(std::lround(left_hole.y)));
  const cv::Rect patch_rect(patch_center.x - half, patch_center.y - half, 2 * half + 1,
                            2 * half + 1);
  if ((patch_rect & cv::Rect(0, 0, roi.left.cols, roi.left.rows)) != patch_rect ||
      patch_rect.br().y > roi.right.rows) {
    why = "the hole is too close to the ROI's border";
    return std::nullopt;
  }
  const double shift_px = ShiftPx(roi);
  const std::optional<RowMatch> match = MatchAlongRowsCoarseToFine(
      roi.left(patch_rect), roi.right.rowRange(patch_rect.y, patch_rect.y + patch_rect.height),
      static_cast<int>(std::floor(patch_center.x + shift_px - roi.max_disparity_px)),
      static_cast<int>(std::ceil(patch_center.x + shift_px - roi.min_disparity_px)));
  if (!match) {
    why = "the hole's disparity range is outside the right ROI";
    return std::nullopt;
  }
  if (match->zncc < options.min_zncc) {
    why = "no ZNCC match of the hole in the right ROI";
    return std::nullopt;
  }
  return cv::Point2d(match->column_px + (left_hole.x - patch_center.x), left_hole.y);
}

// The hole's ellipse in each ROI (steps 1 and 2).
struct HoleEllipses {
  ImageEllipse left, right;
};

// Steps 1 and 2: the hole's ellipses, the left one at the best of `blobs` (the left ROI's
// dark blobs); nullopt with `why` when a step fails.
std::optional<HoleEllipses> FindHoleEllipses(const StereoModelOptions& options,
                                             const RoiPair& roi,
                                             const std::vector<DarkBlob>& blobs,
                                             std::string& why) {
  const double max_radius_px = HoleMaxRadiusPx(options.hole, roi.left.size());
  HoleEllipses holes;
  holes.left = FitHoleEllipseAtBestBlob(options.hole, roi.left, blobs, max_radius_px);
  if (!holes.left.success) {
    why = "left hole: no ellipse";
    return std::nullopt;
  }
  if (!HasEnoughInliers(options.hole, holes.left)) {
    why = "left hole: too few inlier edge points";
    return std::nullopt;
  }
  const std::optional<cv::Point2d> right_guess =
      RightHoleGuess(options, roi, holes.left.ellipse, why);
  if (!right_guess) return std::nullopt;
  holes.right = FitHoleEllipse(options.hole, roi.right, *right_guess, max_radius_px);
  if (!holes.right.success) {
    why = "right " + holes.right.message;
    return std::nullopt;
  }
  if (!HasEnoughInliers(options.hole, holes.right)) {
    why = "right hole: too few inlier edge points";
    return std::nullopt;
  }
  return holes;
}

// Step 3: the hole's 3D circle, when it explains both images; nullopt with `why` otherwise.
std::optional<CircleFit3d> FitHoleCircle(const StereoModelOptions& options,
                                         const Rectification& rect, const RoiPair& roi,
                                         const HoleEllipses& holes, std::string& why) {
  const CircleFit3d circle = FitStereoCircle(options, rect, roi, holes.left, holes.right);
  if (!circle.success) {
    why = "hole: " + circle.message;
    return std::nullopt;
  }
  if (circle.rms_px > options.max_rms_px) {
    why = "hole: residual RMS " + std::to_string(circle.rms_px) + " px too large";
    return std::nullopt;
  }
  if (circle.radius_mm < options.min_hole_radius_mm ||
      circle.radius_mm > options.max_hole_radius_mm) {
    why = "hole: implausible radius";
    return std::nullopt;
  }
  EllipseFitResult left_rect_ellipse = holes.left.ellipse, right_rect_ellipse = holes.right.ellipse;
  left_rect_ellipse.center_px += cv::Point2d(roi.left_roi_rect_px.tl());
  right_rect_ellipse.center_px += cv::Point2d(roi.right_roi_rect_px.tl());
  if (CircleToEllipsePx(rect, circle, {0, 0, 0}, left_rect_ellipse) > options.max_reprojection_px ||
      CircleToEllipsePx(rect, circle, {rect.baseline_mm, 0, 0}, right_rect_ellipse) >
          options.max_reprojection_px) {
    why = "hole: left and right images disagree";
    return std::nullopt;
  }
  return circle;
}

// The hole (steps 1 to 3): its ellipses, its 3D circle, the residual RMS of the circle of its
// edges as found (the gates' and the confidence's; `circle` may have some of them moved,
// OnSharperFlanks), and its edges' blur anisotropy (EdgeBlurAnisotropy, the larger of both
// images').
struct Hole {
  HoleEllipses ellipses;
  CircleFit3d circle;
  double found_rms_px = 0;
  double blur_anisotropy = 0;
};

// `circle` fitted again with both images' widened edges on their sharper flanks
// (SharperFlankEdges), where any moved and that fit's residual RMS is within max_rms_px;
// else `circle`.
CircleFit3d OnSharperFlanks(const StereoModelOptions& options, const Rectification& rect,
                            const RoiPair& roi, const HoleEllipses& holes,
                            const CircleFit3d& circle) {
  const FlankEdges left = SharperFlankEdges(options.hole, roi.left, holes.left);
  const FlankEdges right = SharperFlankEdges(options.hole, roi.right, holes.right);
  if (left.moved + right.moved == 0) return circle;
  HoleEllipses moved = holes;
  moved.left.inliers_px = left.points_px;
  moved.right.inliers_px = right.points_px;
  const CircleFit3d refitted = FitStereoCircle(options, rect, roi, moved.left, moved.right);
  return refitted.success && refitted.rms_px <= options.max_rms_px ? refitted : circle;
}

// The hole among the left ROI's dark `blobs`; in a motion-blurred frame
// (motion_blur_anisotropy) with its edges found again at their half-maximum middles, where
// that hole's circle fits, else with its widened edges on their sharper flanks
// (OnSharperFlanks: motion blur widens edges along it without a second step). nullopt with
// `why` when a step fails.
std::optional<Hole> FindHole(const StereoModelOptions& options, const Rectification& rect,
                             const RoiPair& roi, const std::vector<DarkBlob>& blobs,
                             std::string& why) {
  const std::optional<HoleEllipses> ellipses = FindHoleEllipses(options, roi, blobs, why);
  if (!ellipses) return std::nullopt;
  const double blur_anisotropy =
      std::max(EdgeBlurAnisotropy(options.hole, roi.left, ellipses->left),
               EdgeBlurAnisotropy(options.hole, roi.right, ellipses->right));
  if (blur_anisotropy > options.motion_blur_anisotropy) {
    StereoModelOptions blurred = options;
    blurred.hole.hole_edge_position = EdgePosition::kHalfMaximumMiddle;
    std::string blurred_why;
    if (const std::optional<HoleEllipses> found =
            FindHoleEllipses(blurred, roi, blobs, blurred_why)) {
      if (const std::optional<CircleFit3d> circle =
              FitHoleCircle(blurred, rect, roi, *found, blurred_why))
        return Hole{*found, *circle, circle->rms_px, blur_anisotropy};
    }
  }
  const std::optional<CircleFit3d> circle = FitHoleCircle(options, rect, roi, *ellipses, why);
  if (!circle) return std::nullopt;
  return Hole{*ellipses, OnSharperFlanks(options, rect, roi, *ellipses, *circle), circle->rms_px,
              blur_anisotropy};
}

// center_px, center_in_left_mm and sigma_px of `result` from the hole's circle: its center,
// and its covariance through the raw projection (by differences) plus the error the images
// do not share. That error, s^2 per axis and image, shows in the vertical disagreement d of
// the two images' edges (CircleFit3d), of variance 2 s^2; the rows' average takes half of it
// into v, while the columns' difference is the depth, so u keeps all of the left image's:
// 0.5 (s^2 + s^2 / 2) = 3/8 d^2 more in sigma_px^2.
void SetCenter(const CenterInput& input, const CircleFit3d& circle, CenterResult& result) {
  const cv::Matx33d left_from_rect = input.rect.R1.t();
  const cv::Vec3d center_in_left = left_from_rect * circle.center_rect_mm;
  constexpr double kStepMm = 0.01;
  std::vector<cv::Point3d> points = {cv::Point3d(center_in_left)};
  for (int i = 0; i < 3; ++i) {
    cv::Vec3d step(0, 0, 0);
    step[i] = kStepMm;
    points.emplace_back(center_in_left + left_from_rect * step);  // a step along rectified axis i
  }
  const std::vector<cv::Point2d> projected = ProjectToLeft(input.rig, points);
  cv::Matx23d jacobian;
  for (int i = 0; i < 3; ++i) {
    jacobian(0, i) = (projected[i + 1].x - projected[0].x) / kStepMm;
    jacobian(1, i) = (projected[i + 1].y - projected[0].y) / kStepMm;
  }
  const cv::Matx22d covariance_px = jacobian * circle.center_covariance_mm2 * jacobian.t();
  result.center_px = projected[0];
  result.center_in_left_mm = cv::Point3d(center_in_left);
  const double d = circle.vertical_disagreement_px;
  result.sigma_px =
      std::sqrt(0.5 * (covariance_px(0, 0) + covariance_px(1, 1)) + 3.0 / 8.0 * d * d);
}

// The ellipse inscribed in a raw left box, in left ROI pixels: centered on the box's
// rectified side midpoints, its axes between them.
EllipseFitResult InscribedEllipseInRoi(const CenterInput& input, const cv::Rect2d& box_raw_px) {
  const cv::Point2d c = (box_raw_px.tl() + box_raw_px.br()) / 2;
  const std::vector<cv::Point2d> sides =
      Shifted(RawToRectified(input.rig, input.rect, Camera::kLeft,
                             {{box_raw_px.x, c.y}, {box_raw_px.br().x, c.y},
                              {c.x, box_raw_px.y}, {c.x, box_raw_px.br().y}}),
              -cv::Point2d(input.roi.left_roi_rect_px.tl()));
  const cv::Point2d across = sides[1] - sides[0];
  EllipseFitResult e;
  e.center_px = (sides[0] + sides[1] + sides[2] + sides[3]) / 4;
  e.semi_axis1_px = cv::norm(across) / 2;
  e.semi_axis2_px = cv::norm(sides[3] - sides[2]) / 2;
  e.angle_deg = std::atan2(across.y, across.x) * 180 / CV_PI;
  return e;
}

// The outline's 3D circle, coaxial with the hole's (its center on the line through
// `hole_center_rect_mm` along its normal): its ellipse in the left ROI near the expected
// outline box's (CenterInput) or else from the ROI center, in the right ROI near the left one
// shifted by the best whole-ROI disparity (ZNCC of the ROIs reduced by 8); nullopt when a
// step fails.
std::optional<CircleFit3d> FitOutlineCircle(const StereoModelOptions& options,
                                            const CenterInput& input,
                                            const cv::Vec3d& hole_center_rect_mm) {
  const RoiPair& roi = input.roi;
  const cv::Point2d left_roi_center((roi.left.cols - 1) / 2.0, (roi.left.rows - 1) / 2.0);
  // An ellipse that does not fit its own edges is no outline; the 3D fit's outlier rejection
  // would keep the other image's points alone, whose normal is poorly fixed.
  const auto fits_its_edges = [&](const ImageEllipse& e) {
    return e.success && e.ellipse.rms_distance_px <= options.max_outline_rms_px;
  };
  // An ellipse found near an expected one and 5% larger or smaller is another edge (the
  // rim's, a band's, the background's): the same circle has nearly the same image size in
  // both rectified images (their depths are equal; only the foreshortening differs, by the
  // angle of the baseline), and a predicted outline more than 5% off would not be confirmed
  // (MotionPredictorOptions::max_size_error).
  constexpr double kMaxSizeMismatch = 0.05;
  const auto fits_near = [&](const ImageEllipse& e, const EllipseFitResult& expected) {
    return fits_its_edges(e) &&
           std::abs((e.ellipse.semi_axis1_px + e.ellipse.semi_axis2_px) /
                        (expected.semi_axis1_px + expected.semi_axis2_px) -
                    1) <= kMaxSizeMismatch;
  };
  // Near the predicted outline first (one expected ellipse instead of the ROI's fractions);
  // where that fails, as without one.
  ImageEllipse left;
  if (input.expected_outline_box_px) {
    const EllipseFitResult expected =
        InscribedEllipseInRoi(input, *input.expected_outline_box_px);
    left = FitOutlineEllipse(options.hole, roi.left, left_roi_center, roi.left.size(), expected);
    if (!fits_near(left, expected)) left = {};
  }
  if (!left.success)
    left = FitOutlineEllipse(options.hole, roi.left, left_roi_center, roi.left.size());
  if (!fits_its_edges(left)) return std::nullopt;
  constexpr int kReduction = 8;
  const cv::Mat left_small = ReduceImage(roi.left, kReduction),
                right_small = ReduceImage(roi.right, kReduction);  // the same rows
  // Template center column (integer, as MatchAlongRows takes it) and its search range.
  const int template_center = left_small.cols / 2;
  const double shift_px = ShiftPx(roi);
  const std::optional<RowMatch> match = MatchAlongRows(
      left_small, right_small,
      static_cast<int>(std::floor(template_center + (shift_px - roi.max_disparity_px) / kReduction)),
      static_cast<int>(std::ceil(template_center + (shift_px - roi.min_disparity_px) / kReduction)));
  if (!match) return std::nullopt;
  const double right_center_x =
      left_roi_center.x + (match->column_px - template_center) * kReduction;
  // Near the left outline first, so that both images measure the same edge; where that
  // fails (a whole-ROI disparity pulled by the background), as the left one was found.
  const cv::Point2d right_origin(right_center_x, left_roi_center.y);
  EllipseFitResult near_left = left.ellipse;
  near_left.center_px.x += right_center_x - left_roi_center.x;
  ImageEllipse right =
      FitOutlineEllipse(options.hole, roi.right, right_origin, roi.left.size(), near_left);
  if (!fits_near(right, left.ellipse))
    right = FitOutlineEllipse(options.hole, roi.right, right_origin, roi.left.size());
  // The right's own outline can be another circle of the drogue that the left has too (a
  // band's edge where the left took the outer edge, faint or cut by the ROI): the left
  // near it then.
  if (fits_its_edges(right) && !fits_near(right, left.ellipse)) {
    EllipseFitResult near_right = right.ellipse;
    near_right.center_px.x -= right_center_x - left_roi_center.x;
    const ImageEllipse other =
        FitOutlineEllipse(options.hole, roi.left, left_roi_center, roi.left.size(), near_right);
    if (fits_near(other, right.ellipse)) left = other;
  }
  if (!fits_near(right, left.ellipse)) return std::nullopt;
  const CircleFit3d circle =
      FitStereoCircle(options, input.rect, roi, left, right, hole_center_rect_mm);
  if (!circle.success) return std::nullopt;
  return circle;
}

// `roi` with each image's gray levels stretched linearly so that its darkest pixel is 0 and
// its brightest 255: the hole's and the outline's thresholds (HoleFindingOptions) are gray
// levels of a well-exposed image, and an underexposed or low-gain one would keep few edges.
// Edge positions and ZNCC do not depend on the gain.
RoiPair StretchedToFullRange(const RoiPair& roi) {
  RoiPair out = roi;
  for (cv::Mat* image : {&out.left, &out.right}) {
    double darkest, brightest;
    cv::minMaxLoc(*image, &darkest, &brightest);
    if (!(brightest > darkest)) continue;
    cv::Mat stretched;
    image->convertTo(stretched, CV_8U, 255 / (brightest - darkest),
                     -255 * darkest / (brightest - darkest));
    *image = stretched;
  }
  return out;
}

}  // namespace

void StereoModelOptions::Check() const {
  hole.Check();
  CheckInput(std::isfinite(patch_half_size_factor) && patch_half_size_factor > 0,
             "stereo-model: patch_half_size_factor must be positive");
  CheckInput(std::isfinite(min_zncc) && min_zncc > -1 && min_zncc < 1,
             "stereo-model: min_zncc must be in (-1, 1)");
  circle_fit.Check();
  CheckInput(std::isfinite(max_rms_px) && max_rms_px > 0,
             "stereo-model: max_rms_px must be positive");
  CheckInput(std::isfinite(max_reprojection_px) && max_reprojection_px > 0,
             "stereo-model: max_reprojection_px must be positive");
  CheckInput(std::isfinite(min_hole_radius_mm) && min_hole_radius_mm > 0 &&
                 std::isfinite(max_hole_radius_mm) && max_hole_radius_mm > min_hole_radius_mm,
             "stereo-model: need 0 < min_hole_radius_mm < max_hole_radius_mm");
  CheckInput(std::isfinite(max_outline_rms_px) && max_outline_rms_px > 0,
             "stereo-model: max_outline_rms_px must be positive");
  CheckInput(std::isfinite(max_outline_axis_rms_px) && max_outline_axis_rms_px > 0,
             "stereo-model: max_outline_axis_rms_px must be positive");
  CheckInput(std::isfinite(max_hole_axis_sigma_deg) && max_hole_axis_sigma_deg > 0,
             "stereo-model: max_hole_axis_sigma_deg must be positive");
  CheckInput(std::isfinite(max_hole_axis_blur_anisotropy) && max_hole_axis_blur_anisotropy > 0,
             "stereo-model: max_hole_axis_blur_anisotropy must be positive");
  CheckInput(std::isfinite(motion_blur_anisotropy) && motion_blur_anisotropy > 0,
             "stereo-model: motion_blur_anisotropy must be positive");
}

StereoModelCenterEstimator::StereoModelCenterEstimator(const StereoModelOptions& options)
    : options_(options) {
  options_.Check();
}

CenterResult StereoModelCenterEstimator::Estimate(const CenterInput& given) const {
  CenterResult result;
  std::string why;
  auto lost = [&](const std::string& message) {
    result.message = "stereo-model: " + message;
    return result;
  };
  if (!given.roi.success) return lost("roi: " + given.roi.message);
  const RoiPair stretched = StretchedToFullRange(given.roi);
  const CenterInput input{given.rig,        given.rect,       given.left_raw,
                          given.right_raw,  given.box_raw_px, stretched,
                          given.depth,      given.expected_outline_box_px};
  const RoiPair& roi = input.roi;
  const std::vector<DarkBlob> blobs = FindDarkBlobs(options_.hole, roi.left);
  if (blobs.empty()) return lost("no dark blob near the ROI center");
  std::optional<Hole> hole = FindHole(options_, input.rect, roi, blobs, why);
  if (!hole) {
    // A lit part of the bore can leave the hole's first edges fewer points on one ellipse
    // than a dark spot's: the blobs ranked again with the robust edge selection.
    StereoModelOptions robust = options_;
    robust.hole.robust_blob_scores = true;
    hole = FindHole(robust, input.rect, roi, blobs, why);
  }
  if (!hole) return lost(why);
  const CircleFit3d& circle = hole->circle;
  SetCenter(input, circle, result);

  // The axis: the normal of the outline's circle held coaxial with the hole's, or the hole's
  // normal if it is well determined (the header's rule), or none.
  std::optional<cv::Vec3d> axis_rect;
  if (circle.normal_sigma_deg <= options_.max_hole_axis_sigma_deg &&
      hole->blur_anisotropy <= options_.max_hole_axis_blur_anisotropy)
    axis_rect = circle.normal_rect;
  if (const std::optional<CircleFit3d> outline =
          FitOutlineCircle(options_, input, circle.center_rect_mm)) {
    if (outline->rms_px <= options_.max_outline_rms_px)
      result.outline_box_px = RawLeftBoxOfCircle(input.rig, input.rect, *outline);
    if (outline->rms_px <= options_.max_outline_axis_rms_px) axis_rect = outline->normal_rect;
  }
  if (axis_rect) {
    if ((*axis_rect)[2] < 0) axis_rect = -*axis_rect;
    result.axis_in_left = input.rect.R1.t() * *axis_rect;
  }

  result.diagnostics = EdgeFitDiagnostics{RectifiedToRaw(
      input.rig, input.rect, Camera::kLeft,
      Shifted(hole->ellipses.left.inliers_px, roi.left_roi_rect_px.tl()))};
  const double inlier_share = static_cast<double>(std::min(hole->ellipses.left.inliers_px.size(),
                                                           hole->ellipses.right.inliers_px.size())) /
                              options_.hole.num_rays;
  result.confidence =
      std::clamp(inlier_share * (1 - hole->found_rms_px / options_.max_rms_px), 0.0, 1.0);
  result.success = true;
  result.message = "ok";
  return result;
}

}  // namespace drogue
