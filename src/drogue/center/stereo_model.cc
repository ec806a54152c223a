#include "drogue/center/stereo_model.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <optional>

#include "drogue/util/error.h"
#include "drogue/util/image.h"

namespace drogue {
namespace {

// The points the ellipse fit kept: those within its final outlier threshold.
std::vector<cv::Point2d> EllipseInliers(const EllipseFitOptions& options, const EllipseFitResult& e,
                                        const std::vector<cv::Point2d>& points) {
  std::vector<double> distances;
  for (const cv::Point2d& p : points) distances.push_back(SampsonDistance(e, p));
  std::vector<double> sorted = distances;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double max_distance = std::max(options.outlier_min_distance_px,
                                       options.outlier_median_factor * sorted[sorted.size() / 2]);
  std::vector<cv::Point2d> inliers;
  for (size_t i = 0; i < points.size(); ++i) {
    if (distances[i] <= max_distance) inliers.push_back(points[i]);
  }
  return inliers;
}

// Dark blobs of `roi`'s central part: local maxima of the center-surround contrast
// G(3 sigma) * roi - G(sigma) * roi (a dark disc on a brighter surround scores higher than
// a dark band, which is dark around it too), the strongest first, with their contrast,
// gray levels. Computed on an area-reduced copy, as good at this blur and much faster.
struct DarkBlob {
  cv::Point2d center_px;
  double contrast = 0;
};

std::vector<DarkBlob> FindDarkBlobs(const StereoModelOptions& options, const cv::Mat& roi) {
  const double sigma_px = options.blob_blur_fraction * std::min(roi.cols, roi.rows);
  const int reduction = std::max(1, static_cast<int>(sigma_px / 2));
  cv::Mat reduced, center, surround;
  ReduceImage(roi, reduction).convertTo(reduced, CV_32F);
  const double sigma = std::max(0.5, sigma_px / reduction);
  cv::GaussianBlur(reduced, center, cv::Size(), sigma);
  cv::GaussianBlur(reduced, surround, cv::Size(), 3 * sigma);
  const cv::Mat contrast = surround - center;
  cv::Mat dilated;
  const int window = 2 * static_cast<int>(std::ceil(sigma)) + 1;
  cv::dilate(contrast, dilated,
             cv::getStructuringElement(cv::MORPH_RECT, cv::Size(window, window)));
  const double margin = (1 - options.blob_search_fraction) / 2;
  std::vector<DarkBlob> blobs;
  for (int y = static_cast<int>(margin * contrast.rows); y < (1 - margin) * contrast.rows; ++y) {
    for (int x = static_cast<int>(margin * contrast.cols); x < (1 - margin) * contrast.cols; ++x) {
      const float value = contrast.at<float>(y, x);
      if (value < dilated.at<float>(y, x) || value < options.min_blob_contrast) continue;
      // Reduced pixel i covers full pixels [i r, (i + 1) r): its center is at (i + 0.5) r - 0.5.
      blobs.push_back({{(x + 0.5) * reduction - 0.5, (y + 0.5) * reduction - 0.5}, value});
    }
  }
  std::sort(blobs.begin(), blobs.end(),
            [](const DarkBlob& a, const DarkBlob& b) { return a.contrast > b.contrast; });
  if (static_cast<int>(blobs.size()) > options.max_blob_candidates)
    blobs.resize(options.max_blob_candidates);
  return blobs;
}

// On each ray from `guess_px`, the first dark-to-bright edge walking outwards that is strong
// enough (absolutely, and relative to the ray's strongest such edge).
std::vector<cv::Point2d> FirstDarkToBrightEdges(const StereoModelOptions& options,
                                                const cv::Mat& image, cv::Point2d guess_px,
                                                double max_radius_px) {
  SubpixelEdgeOptions edge;
  edge.min_strength = options.min_edge_strength;
  edge.smoothing_px = options.edge_smoothing_px;
  edge.polarity = EdgePolarity::kDarkToBright;
  std::vector<cv::Point2d> points;
  for (int r = 0; r < options.num_rays; ++r) {
    const double angle = 2 * CV_PI * r / options.num_rays;
    const cv::Point2d direction(std::cos(angle), std::sin(angle));
    const std::vector<SubpixelEdge> edges =
        FindSubpixelEdges(edge, SampleLine(image, guess_px + options.hole_min_radius_px * direction,
                                           guess_px + max_radius_px * direction, 1.0));
    double strongest = 0;
    for (const SubpixelEdge& e : edges) strongest = std::max(strongest, e.strength);
    for (const SubpixelEdge& e : edges) {
      if (e.strength >= options.min_relative_strength * strongest) {
        points.push_back(e.point_px);
        break;
      }
    }
  }
  return points;
}

// An ellipse and the edge points it kept, ROI pixels.
struct ImageEllipse {
  bool success = false;
  std::string message;
  EllipseFitResult ellipse;
  std::vector<cv::Point2d> inliers_px;
};

ImageEllipse FitHoleEllipse(const StereoModelOptions& options, const cv::Mat& image,
                            cv::Point2d guess_px, double max_radius_px) {
  ImageEllipse out;
  for (int i = 0; i < options.hole_iterations; ++i) {
    const std::vector<cv::Point2d> points =
        FirstDarkToBrightEdges(options, image, guess_px, max_radius_px);
    out.ellipse = FitEllipseToPoints(options.ellipse, points);
    if (!out.ellipse.success) {
      out.message = "hole ellipse: " + out.ellipse.message;
      return out;
    }
    guess_px = out.ellipse.center_px;
    if (i + 1 == options.hole_iterations) {
      out.inliers_px = EllipseInliers(options.ellipse, out.ellipse, points);
    }
  }
  out.success = true;
  return out;
}

// Distance from an ellipse's center to the ellipse along `direction` (unit), px.
double EllipseRadiusPx(const EllipseFitResult& e, cv::Point2d direction) {
  const double angle = e.angle_deg * CV_PI / 180;
  const double x = std::cos(angle) * direction.x + std::sin(angle) * direction.y;
  const double y = -std::sin(angle) * direction.x + std::cos(angle) * direction.y;
  return 1 / std::hypot(x / e.semi_axis1_px, y / e.semi_axis2_px);
}

// The drogue's outline: on rays from `origin_px`, the strong edge nearest to an expected
// ellipse, first the one inscribed in the box (`roi_size` scaled by outline_box_fraction)
// around the origin (the box encloses the drogue; background edges lie beyond the outline,
// band edges inside it), then, twice, the last fit, from its center. Rays end 3 px inside
// the image, where the replicated border would make an edge of its own.
ImageEllipse FitOutlineEllipse(const StereoModelOptions& options, const cv::Mat& image,
                               cv::Point2d origin_px, cv::Size roi_size) {
  ImageEllipse out;
  const double min_radius_px =
      options.outline_min_radius_fraction * std::min(roi_size.width, roi_size.height) / 2;
  const double max_radius_px =
      options.outline_max_radius_fraction * std::max(roi_size.width, roi_size.height) / 2;
  constexpr double kBorderPx = 3;
  constexpr int kRounds = 3;
  SubpixelEdgeOptions edge;
  edge.min_strength = options.min_edge_strength;
  edge.smoothing_px = options.edge_smoothing_px;
  EllipseFitResult expected;
  expected.center_px = origin_px;
  expected.semi_axis1_px = options.outline_box_fraction * roi_size.width / 2;
  expected.semi_axis2_px = options.outline_box_fraction * roi_size.height / 2;
  for (int round = 0; round < kRounds; ++round) {
    const cv::Point2d origin = expected.center_px;
    std::vector<cv::Point2d> points;
    for (int r = 0; r < options.num_rays; ++r) {
      const double angle = 2 * CV_PI * r / options.num_rays;
      const cv::Point2d direction(std::cos(angle), std::sin(angle));
      double end_px = max_radius_px;
      if (direction.x > 1e-9)
        end_px = std::min(end_px, (image.cols - 1 - kBorderPx - origin.x) / direction.x);
      if (direction.x < -1e-9) end_px = std::min(end_px, (kBorderPx - origin.x) / direction.x);
      if (direction.y > 1e-9)
        end_px = std::min(end_px, (image.rows - 1 - kBorderPx - origin.y) / direction.y);
      if (direction.y < -1e-9) end_px = std::min(end_px, (kBorderPx - origin.y) / direction.y);
      if (end_px < min_radius_px + 5) continue;
      const std::vector<SubpixelEdge> edges = FindSubpixelEdges(
          edge,
          SampleLine(image, origin + min_radius_px * direction, origin + end_px * direction, 1.0));
      const double expected_px = EllipseRadiusPx(expected, direction) - min_radius_px;
      const auto nearest = std::min_element(
          edges.begin(), edges.end(), [&](const SubpixelEdge& a, const SubpixelEdge& b) {
            return std::abs(a.position_px - expected_px) < std::abs(b.position_px - expected_px);
          });
      if (nearest != edges.end()) points.push_back(nearest->point_px);
    }
    out.ellipse = FitEllipseToPoints(options.ellipse, points);
    if (!out.ellipse.success) {
      out.message = "outline ellipse: " + out.ellipse.message;
      return out;
    }
    out.inliers_px = EllipseInliers(options.ellipse, out.ellipse, points);
    expected = out.ellipse;
  }
  out.success =
      static_cast<int>(out.inliers_px.size()) >= options.min_inlier_fraction * options.num_rays;
  if (!out.success) out.message = "outline: too few inlier edge points";
  return out;
}

// The column (ROI pixels of `search`) where the center of `patch` matches best along
// `search`'s rows (all of them), between columns first_px and last_px (template centers),
// by ZNCC with a parabola through the peak; and the peak's ZNCC. nullopt if out of range.
struct RowMatch {
  double column_px = 0;
  double zncc = 0;
};

std::optional<RowMatch> MatchAlongRows(const cv::Mat& patch, const cv::Mat& search, int first_px,
                                       int last_px) {
  const int half = patch.cols / 2;
  first_px = std::max(first_px, half);
  last_px = std::min(last_px, search.cols - 1 - (patch.cols - 1 - half));
  if (last_px < first_px || search.rows != patch.rows) return std::nullopt;
  cv::Mat scores;
  cv::matchTemplate(search.colRange(first_px - half, last_px - half + patch.cols), patch, scores,
                    cv::TM_CCOEFF_NORMED);
  cv::Point best;
  double best_score = 0;
  cv::minMaxLoc(scores, nullptr, &best_score, nullptr, &best);
  double offset = 0;
  if (best.x > 0 && best.x + 1 < scores.cols) {
    const double a = scores.at<float>(0, best.x - 1), b = best_score,
                 c = scores.at<float>(0, best.x + 1);
    const double curvature = a - 2 * b + c;
    if (curvature < 0) offset = 0.5 * (a - c) / curvature;
  }
  return RowMatch{first_px + best.x + offset, best_score};
}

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

// Residual of one edge point for the circle (center C, plane normal (tilt_x, tilt_y, 1),
// radius r): the in-plane distance of the ray's plane crossing from the circle, scaled to
// pixels by f / Z.
struct CircleEdgeResidual {
  CircleEdgeResidual(const cv::Vec3d& origin, const cv::Vec3d& ray, double focal_px)
      : origin_(origin), ray_(ray), focal_px_(focal_px) {}

  template <typename T>
  bool operator()(const T* center, const T* tilt, const T* radius, T* residual) const {
    const T n[3] = {tilt[0], tilt[1], T(1)};
    T to_center[3], num = T(0), den = T(0);
    for (int i = 0; i < 3; ++i) {
      to_center[i] = center[i] - origin_[i];
      num += n[i] * to_center[i];
      den += n[i] * ray_[i];
    }
    const T t = num / den;
    T squared = T(0);
    for (int i = 0; i < 3; ++i) {
      const T offset = t * ray_[i] - to_center[i];
      squared += offset * offset;
    }
    residual[0] = (ceres::sqrt(squared) - radius[0]) * focal_px_ / (origin_[2] + t * ray_[2]);
    return true;
  }

  cv::Vec3d origin_, ray_;
  double focal_px_;
};

// Rectified pixel of `point_rect_mm` in the camera at `origin_rect_mm`.
cv::Point2d ProjectRectified(const Rectification& rect, const cv::Vec3d& origin_rect_mm,
                             const cv::Vec3d& point_rect_mm) {
  const cv::Vec3d p = point_rect_mm - origin_rect_mm;
  return {rect.focal_px * p[0] / p[2] + rect.cx_px, rect.focal_px * p[1] / p[2] + rect.cy_px};
}

// `count` points evenly spaced on the circle, rectified left frame, mm.
std::vector<cv::Vec3d> CirclePoints(const CircleFit3d& circle, int count) {
  const cv::Vec3d n = circle.normal_rect;
  const cv::Vec3d e1 =
      cv::normalize(n.cross(std::abs(n[0]) < 0.9 ? cv::Vec3d(1, 0, 0) : cv::Vec3d(0, 1, 0)));
  const cv::Vec3d e2 = n.cross(e1);
  std::vector<cv::Vec3d> points;
  for (int i = 0; i < count; ++i) {
    const double a = 2 * CV_PI * i / count;
    points.push_back(circle.center_rect_mm +
                     circle.radius_mm * (std::cos(a) * e1 + std::sin(a) * e2));
  }
  return points;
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

// A fit of one circle seen in both ROIs: ellipses in ROI pixels, the 3D circle.
struct StereoCircle {
  bool success = false;
  std::string message;
  ImageEllipse left, right;
  CircleFit3d circle;
};

// Shifts ROI-pixel points and the ellipse to rectified pixels of the whole image.
std::vector<cv::Point2d> Shifted(const std::vector<cv::Point2d>& points, cv::Point2d offset) {
  std::vector<cv::Point2d> out;
  for (const cv::Point2d& p : points) out.push_back(p + offset);
  return out;
}

// The 3D circle of two image ellipses (ROI pixels), started from their triangulation.
StereoCircle FitStereoCircle(const StereoModelOptions& options, const Rectification& rect,
                             const RoiPair& roi, ImageEllipse left, ImageEllipse right) {
  StereoCircle out;
  const cv::Point2d left_offset = roi.left_roi_rect_px.tl(),
                    right_offset = roi.right_roi_rect_px.tl();
  const cv::Point2d left_center = left.ellipse.center_px + left_offset;
  const cv::Point2d right_center = right.ellipse.center_px + right_offset;
  const double disparity_px = left_center.x - right_center.x;
  if (!(disparity_px > 0)) {
    out.message = "non-positive disparity";
    return out;
  }
  const double z_mm = rect.DepthAtDisparity(disparity_px);
  const double y_px = 0.5 * (left_center.y + right_center.y);
  const cv::Vec3d initial_center(z_mm * (left_center.x - rect.cx_px) / rect.focal_px,
                                 z_mm * (y_px - rect.cy_px) / rect.focal_px, z_mm);
  const double semi_axes_px = 0.25 * (left.ellipse.semi_axis1_px + left.ellipse.semi_axis2_px +
                                      right.ellipse.semi_axis1_px + right.ellipse.semi_axis2_px);
  out.circle = FitCircle3d(rect, Shifted(left.inliers_px, left_offset),
                           Shifted(right.inliers_px, right_offset), initial_center,
                           semi_axes_px * z_mm / rect.focal_px, options.huber_px);
  out.left = std::move(left);
  out.right = std::move(right);
  out.success = out.circle.success;
  out.message = out.circle.message;
  return out;
}

}  // namespace

void StereoModelOptions::Check() const {
  auto fraction = [](double v) { return std::isfinite(v) && v > 0 && v <= 1; };
  CheckInput(fraction(blob_blur_fraction), "stereo-model: blob_blur_fraction must be in (0, 1]");
  CheckInput(fraction(blob_search_fraction),
             "stereo-model: blob_search_fraction must be in (0, 1]");
  CheckInput(num_rays >= 8, "stereo-model: num_rays must be at least 8");
  CheckInput(std::isfinite(hole_min_radius_px) && hole_min_radius_px >= 0,
             "stereo-model: hole_min_radius_px must be >= 0");
  CheckInput(fraction(hole_max_radius_fraction),
             "stereo-model: hole_max_radius_fraction must be in (0, 1]");
  CheckInput(hole_iterations >= 1, "stereo-model: hole_iterations must be at least 1");
  CheckInput(std::isfinite(min_edge_strength) && min_edge_strength > 0,
             "stereo-model: min_edge_strength must be positive");
  CheckInput(std::isfinite(min_relative_strength) && min_relative_strength >= 0 &&
                 min_relative_strength <= 1,
             "stereo-model: min_relative_strength must be in [0, 1]");
  CheckInput(std::isfinite(edge_smoothing_px) && edge_smoothing_px >= 0,
             "stereo-model: edge_smoothing_px must be >= 0");
  ellipse.Check();
  CheckInput(fraction(min_inlier_fraction), "stereo-model: min_inlier_fraction must be in (0, 1]");
  CheckInput(std::isfinite(min_blob_contrast) && min_blob_contrast > 0,
             "stereo-model: min_blob_contrast must be positive");
  CheckInput(max_blob_candidates >= 1, "stereo-model: max_blob_candidates must be at least 1");
  CheckInput(std::isfinite(patch_half_size_factor) && patch_half_size_factor > 0,
             "stereo-model: patch_half_size_factor must be positive");
  CheckInput(std::isfinite(min_zncc) && min_zncc > -1 && min_zncc < 1,
             "stereo-model: min_zncc must be in (-1, 1)");
  CheckInput(std::isfinite(huber_px) && huber_px > 0, "stereo-model: huber_px must be positive");
  CheckInput(std::isfinite(edge_correlation_px) && edge_correlation_px > 0,
             "stereo-model: edge_correlation_px must be positive");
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
  CheckInput(
      outline_min_radius_fraction > 0 && outline_max_radius_fraction > outline_min_radius_fraction,
      "stereo-model: need 0 < outline_min_radius_fraction < outline_max_radius_fraction");
}

CircleFit3d FitCircle3d(const Rectification& rect, const std::vector<cv::Point2d>& left_px,
                        const std::vector<cv::Point2d>& right_px,
                        const cv::Vec3d& initial_center_rect_mm, double initial_radius_mm,
                        double huber_px) {
  CircleFit3d out;
  std::array<double, 3> center = {initial_center_rect_mm[0], initial_center_rect_mm[1],
                                  initial_center_rect_mm[2]};
  std::array<double, 2> tilt = {0, 0};
  double radius = initial_radius_mm;
  ceres::Problem problem;
  std::vector<CircleEdgeResidual> residuals;
  std::vector<ceres::ResidualBlockId> blocks;
  for (const auto& [points, origin] : {std::pair(&left_px, cv::Vec3d(0, 0, 0)),
                                       std::pair(&right_px, cv::Vec3d(rect.baseline_mm, 0, 0))}) {
    for (const cv::Point2d& p : *points) {
      const cv::Vec3d ray((p.x - rect.cx_px) / rect.focal_px, (p.y - rect.cy_px) / rect.focal_px,
                          1);
      residuals.emplace_back(origin, ray, rect.focal_px);
      blocks.push_back(problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<CircleEdgeResidual, 1, 3, 2, 1>(
              new CircleEdgeResidual(origin, ray, rect.focal_px)),
          new ceres::HuberLoss(huber_px), center.data(), tilt.data(), &radius));
    }
  }
  if (residuals.size() < 12) {
    out.message = "too few edge points for a 3D circle";
    return out;
  }
  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = ceres::DENSE_QR;
  solver_options.max_num_iterations = 100;
  solver_options.logging_type = ceres::SILENT;
  // Points the Huber loss only down-weights would still pull the circle: after a fit, those
  // beyond max(2 Huber scales, 4.5 median residuals) leave the problem, and it is solved again.
  constexpr int kOutlierRounds = 2;
  std::vector<bool> inlier(residuals.size(), true);
  double sum_squares = 0;
  int num_points = 0;
  for (int round = 0;; ++round) {
    ceres::Solver::Summary summary;
    ceres::Solve(solver_options, &problem, &summary);
    if (summary.termination_type != ceres::CONVERGENCE) {
      out.message = "3D circle fit did not converge";
      return out;
    }
    std::vector<double> abs_residuals;
    for (size_t i = 0; i < residuals.size(); ++i) {
      double value = 0;
      residuals[i](center.data(), tilt.data(), &radius, &value);
      abs_residuals.push_back(std::abs(value));
    }
    std::vector<double> sorted;
    for (size_t i = 0; i < residuals.size(); ++i) {
      if (inlier[i]) sorted.push_back(abs_residuals[i]);
    }
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    const double max_residual = std::max(2 * huber_px, 4.5 * sorted[sorted.size() / 2]);
    bool changed = false;
    sum_squares = 0;
    num_points = 0;
    for (size_t i = 0; i < residuals.size(); ++i) {
      if (inlier[i] && (abs_residuals[i] > max_residual) && round < kOutlierRounds) {
        problem.RemoveResidualBlock(blocks[i]);
        inlier[i] = false;
        changed = true;
      }
      if (inlier[i]) {
        sum_squares += abs_residuals[i] * abs_residuals[i];
        ++num_points;
      }
    }
    if (!changed || num_points < 12) break;
  }
  if (num_points < 12) {
    out.message = "too few inlier edge points for a 3D circle";
    return out;
  }
  out.num_inliers = num_points;
  out.rms_px = std::sqrt(sum_squares / num_points);
  out.center_rect_mm = {center[0], center[1], center[2]};
  out.normal_rect = cv::normalize(cv::Vec3d(tilt[0], tilt[1], 1));
  out.radius_mm = radius;
  if (!std::isfinite(out.rms_px) || !(center[2] > 0) || !(radius > 0)) {
    out.message = "3D circle fit gave no finite circle in front of the cameras";
    return out;
  }
  ceres::Covariance::Options covariance_options;
  covariance_options.algorithm_type = ceres::DENSE_SVD;
  covariance_options.null_space_rank = -1;
  ceres::Covariance covariance(covariance_options);
  const std::vector<std::pair<const double*, const double*>> blocks_wanted = {
      {center.data(), center.data()}, {tilt.data(), tilt.data()}};
  double c[9], t[4];
  if (!covariance.Compute(blocks_wanted, &problem) ||
      !covariance.GetCovarianceBlock(center.data(), center.data(), c) ||
      !covariance.GetCovarianceBlock(tilt.data(), tilt.data(), t)) {
    out.message = "3D circle fit has no covariance";
    return out;
  }
  const double residual_variance = sum_squares / std::max(1, num_points - 6);
  out.center_covariance_mm2 = cv::Matx33d(c) * residual_variance;
  // The normal n = v / |v|, v = (tilt_x, tilt_y, 1): dn = (I - n n^T) / |v| dv; its largest
  // variance is the worst direction's squared angle.
  const cv::Vec3d v(tilt[0], tilt[1], 1);
  const cv::Matx33d projector = (cv::Matx33d::eye() - out.normal_rect * out.normal_rect.t()) *
                                (1 / cv::norm(v));
  const cv::Matx32d d_normal_d_tilt(projector(0, 0), projector(0, 1), projector(1, 0),
                                    projector(1, 1), projector(2, 0), projector(2, 1));
  const cv::Matx33d normal_covariance =
      d_normal_d_tilt * cv::Matx22d(t) * d_normal_d_tilt.t() * residual_variance;
  cv::Vec3d eigenvalues;
  cv::eigen(normal_covariance, eigenvalues);
  out.normal_sigma_deg = std::sqrt(std::max(0.0, eigenvalues[0])) * 180 / CV_PI;
  out.success = true;
  out.message = "ok";
  return out;
}

StereoModelCenterEstimator::StereoModelCenterEstimator(const StereoModelOptions& options)
    : options_(options) {
  options_.Check();
}

CenterResult StereoModelCenterEstimator::Estimate(const CenterInput& input) const {
  CenterResult result;
  auto lost = [&](const std::string& why) {
    result.message = "stereo-model: " + why;
    return result;
  };
  const RoiPair& roi = input.roi;
  const Rectification& rect = input.rect;
  if (!roi.success) return lost("roi: " + roi.message);
  const cv::Point2d left_offset = roi.left_roi_rect_px.tl(),
                    right_offset = roi.right_roi_rect_px.tl();
  const cv::Vec3d left_origin(0, 0, 0), right_origin(rect.baseline_mm, 0, 0);

  // The hole in the left ROI.
  const std::vector<DarkBlob> blobs = FindDarkBlobs(options_, roi.left);
  if (blobs.empty()) return lost("no dark blob near the ROI center");
  const double hole_max_radius_px =
      options_.hole_max_radius_fraction * std::min(roi.left.cols, roi.left.rows) / 2;
  const int min_inliers =
      static_cast<int>(std::ceil(options_.min_inlier_fraction * options_.num_rays));
  // The candidate whose edges an ellipse explains best after one round (in contrast order,
  // stopping at one that explains 90% of the rays), then its remaining rounds.
  StereoModelOptions one_round = options_;
  one_round.hole_iterations = 1;
  ImageEllipse left;
  for (const DarkBlob& blob : blobs) {
    ImageEllipse candidate =
        FitHoleEllipse(one_round, roi.left, blob.center_px, hole_max_radius_px);
    if (candidate.success && candidate.inliers_px.size() > left.inliers_px.size())
      left = std::move(candidate);
    if (left.inliers_px.size() >= 0.9 * options_.num_rays) break;
  }
  if (left.success && options_.hole_iterations > 1) {
    StereoModelOptions remaining = options_;
    remaining.hole_iterations = options_.hole_iterations - 1;
    left = FitHoleEllipse(remaining, roi.left, left.ellipse.center_px, hole_max_radius_px);
  }
  if (!left.success) return lost("left hole: no ellipse");
  if (static_cast<int>(left.inliers_px.size()) < min_inliers)
    return lost("left hole: too few inlier edge points");

  // The hole in the right ROI: ZNCC of a patch around the left hole along its rows.
  const cv::Point2d left_hole = left.ellipse.center_px;
  const int half = std::max(3, static_cast<int>(std::lround(options_.patch_half_size_factor *
                                                            std::max(left.ellipse.semi_axis1_px,
                                                                     left.ellipse.semi_axis2_px))));
  const cv::Point patch_center(static_cast<int>(std::lround(left_hole.x)),
                               static_cast<int>(std::lround(left_hole.y)));
  const cv::Rect patch_rect(patch_center.x - half, patch_center.y - half, 2 * half + 1,
                            2 * half + 1);
  if ((patch_rect & cv::Rect(0, 0, roi.left.cols, roi.left.rows)) != patch_rect ||
      patch_rect.br().y > roi.right.rows) {
    return lost("the hole is too close to the ROI's border");
  }
  // Right ROI column of a left ROI column at disparity d: x + left_offset.x - d - right_offset.x.
  const double shift_px = left_offset.x - right_offset.x;
  const std::optional<RowMatch> match = MatchAlongRowsCoarseToFine(
      roi.left(patch_rect), roi.right.rowRange(patch_rect.y, patch_rect.y + patch_rect.height),
      static_cast<int>(std::floor(patch_center.x + shift_px - roi.max_disparity_px)),
      static_cast<int>(std::ceil(patch_center.x + shift_px - roi.min_disparity_px)));
  if (!match) return lost("the hole's disparity range is outside the right ROI");
  if (match->zncc < options_.min_zncc) return lost("no ZNCC match of the hole in the right ROI");
  const cv::Point2d right_guess(match->column_px + (left_hole.x - patch_center.x), left_hole.y);
  ImageEllipse right = FitHoleEllipse(options_, roi.right, right_guess, hole_max_radius_px);
  if (!right.success) return lost("right " + right.message);
  if (static_cast<int>(right.inliers_px.size()) < min_inliers)
    return lost("right hole: too few inlier edge points");

  // The hole's 3D circle, and whether it explains both images.
  const EllipseFitResult left_ellipse = left.ellipse, right_ellipse = right.ellipse;
  const double inlier_share =
      static_cast<double>(std::min(left.inliers_px.size(), right.inliers_px.size())) /
      options_.num_rays;
  const std::vector<cv::Point2d> left_points_px = Shifted(left.inliers_px, left_offset);
  const StereoCircle hole = FitStereoCircle(options_, rect, roi, std::move(left), std::move(right));
  if (!hole.success) return lost("hole: " + hole.message);
  const CircleFit3d& circle = hole.circle;
  if (circle.rms_px > options_.max_rms_px)
    return lost("hole: residual RMS " + std::to_string(circle.rms_px) + " px too large");
  if (circle.radius_mm < options_.min_hole_radius_mm ||
      circle.radius_mm > options_.max_hole_radius_mm) {
    return lost("hole: implausible radius");
  }
  EllipseFitResult left_rect_ellipse = left_ellipse, right_rect_ellipse = right_ellipse;
  left_rect_ellipse.center_px += left_offset;
  right_rect_ellipse.center_px += right_offset;
  if (CircleToEllipsePx(rect, circle, left_origin, left_rect_ellipse) >
          options_.max_reprojection_px ||
      CircleToEllipsePx(rect, circle, right_origin, right_rect_ellipse) >
          options_.max_reprojection_px) {
    return lost("hole: left and right images disagree");
  }

  // Center, its predicted error (covariance through the raw projection, by differences).
  const cv::Matx33d left_from_rect = rect.R1.t();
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
  // Neighbouring edge points share blur and smoothing: rays closer than the correlation
  // length are not independent measurements (see StereoModelOptions::edge_correlation_px).
  const double hole_radius_px =
      rect.focal_px * circle.radius_mm / std::max(circle.center_rect_mm[2], 1.0);
  const double ray_spacing_px = 2 * CV_PI * hole_radius_px / options_.num_rays;
  const double correlation = std::max(1.0, options_.edge_correlation_px / ray_spacing_px);
  result.sigma_px = std::sqrt(0.5 * correlation * (covariance_px(0, 0) + covariance_px(1, 1)));

  // The axis: from the outline's 3D center to the hole's; the outline's right-image rays
  // start at the left ROI center shifted by the ROI pair's best whole-ROI disparity. Without
  // the outline, the hole's normal if it is well determined (the header's rule).
  std::optional<cv::Vec3d> axis_rect;
  if (std::sqrt(correlation) * circle.normal_sigma_deg <= options_.max_hole_axis_sigma_deg)
    axis_rect = circle.normal_rect;
  const cv::Point2d left_roi_center((roi.left.cols - 1) / 2.0, (roi.left.rows - 1) / 2.0);
  ImageEllipse left_outline =
      FitOutlineEllipse(options_, roi.left, left_roi_center, roi.left.size());
  if (left_outline.success) {
    constexpr int kReduction = 8;
    const cv::Mat left_small = ReduceImage(roi.left, kReduction),
                  right_small = ReduceImage(roi.right, kReduction);  // the same rows
    // Template center column (integer, as MatchAlongRows takes it) and its search range.
    const int template_center = left_small.cols / 2;
    const std::optional<RowMatch> outline_match = MatchAlongRows(
        left_small, right_small,
        static_cast<int>(
            std::floor(template_center + (shift_px - roi.max_disparity_px) / kReduction)),
        static_cast<int>(
            std::ceil(template_center + (shift_px - roi.min_disparity_px) / kReduction)));
    if (outline_match) {
      const double right_center_x =
          left_roi_center.x + (outline_match->column_px - template_center) * kReduction;
      ImageEllipse right_outline = FitOutlineEllipse(
          options_, roi.right, cv::Point2d(right_center_x, left_roi_center.y), roi.left.size());
      if (right_outline.success) {
        const StereoCircle outline =
            FitStereoCircle(options_, rect, roi, std::move(left_outline), std::move(right_outline));
        if (outline.success && outline.circle.rms_px <= options_.max_outline_rms_px)
          result.outline_box_px = RawLeftBoxOfCircle(input.rig, rect, outline.circle);
        if (outline.success && outline.circle.rms_px <= options_.max_outline_axis_rms_px)
          axis_rect = cv::normalize(circle.center_rect_mm - outline.circle.center_rect_mm);
      }
    }
  }
  if (axis_rect) {
    if ((*axis_rect)[2] < 0) axis_rect = -*axis_rect;
    result.axis_in_left = left_from_rect * *axis_rect;
  }

  result.edge_points_px = RectifiedToRaw(input.rig, rect, Camera::kLeft, left_points_px);
  result.confidence =
      std::clamp(inlier_share * (1 - circle.rms_px / options_.max_rms_px), 0.0, 1.0);
  result.success = true;
  result.message = "ok";
  return result;
}

}  // namespace drogue
