#include "drogue/center/ellipse.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "drogue/util/error.h"

namespace drogue {
namespace {


bool FitOnce(const EllipseFitOptions& options, const std::vector<cv::Point2d>& points,
             EllipseFitResult* e) {
  std::vector<cv::Point2f> points_f(points.begin(), points.end());
  const cv::RotatedRect box =
      options.method == EllipseFitMethod::kDirect ? cv::fitEllipseDirect(points_f)
                                                  : cv::fitEllipseAMS(points_f);
  e->center_px = box.center;
  e->semi_axis1_px = 0.5 * box.size.width;
  e->semi_axis2_px = 0.5 * box.size.height;
  e->angle_deg = box.angle;
  return std::isfinite(e->center_px.x) && std::isfinite(e->center_px.y) &&
         std::isfinite(e->angle_deg) && std::isfinite(e->semi_axis1_px) &&
         std::isfinite(e->semi_axis2_px) && e->semi_axis1_px > 0 && e->semi_axis2_px > 0 &&
         std::min(e->semi_axis1_px, e->semi_axis2_px) >=
             options.min_axis_ratio * std::max(e->semi_axis1_px, e->semi_axis2_px);
}

}  // namespace

SampsonDistanceTo::SampsonDistanceTo(const EllipseFitResult& e)
    : center_px_(e.center_px),
      cos_(std::cos(e.angle_deg * CV_PI / 180)),
      sin_(std::sin(e.angle_deg * CV_PI / 180)),
      a2_(e.semi_axis1_px * e.semi_axis1_px),
      b2_(e.semi_axis2_px * e.semi_axis2_px) {}

double SampsonDistanceTo::operator()(cv::Point2d p) const {
  const double dx = p.x - center_px_.x, dy = p.y - center_px_.y;
  const double x = cos_ * dx + sin_ * dy;
  const double y = -sin_ * dx + cos_ * dy;
  const double f = x * x / a2_ + y * y / b2_ - 1;
  const double gx = x / a2_, gy = y / b2_;  // px-scale values: no need for hypot's care
  const double gradient = 2 * std::sqrt(gx * gx + gy * gy);
  return gradient > 0 ? std::abs(f) / gradient : std::sqrt(std::min(a2_, b2_));
}

double SampsonDistance(const EllipseFitResult& e, cv::Point2d p) { return SampsonDistanceTo(e)(p); }

void RadialEdgeOptions::Check() const {
  CheckInput(std::isfinite(min_radius_px) && min_radius_px >= 0,
             "RadialEdgeOptions.min_radius_px must be >= 0");
  CheckInput(std::isfinite(max_radius_px) && max_radius_px > min_radius_px,
             "RadialEdgeOptions.max_radius_px must exceed min_radius_px");
  CheckInput(num_rays >= 3, "RadialEdgeOptions.num_rays must be >= 3");
  CheckInput(std::isfinite(step_px) && step_px > 0, "RadialEdgeOptions.step_px must be positive");
  CheckInput(min_points >= 1, "RadialEdgeOptions.min_points must be >= 1");
  edge.Check();
}

RimEdgePointsResult FindRadialEdgePoints(const RadialEdgeOptions& options, const cv::Mat& gray,
                                         cv::Point2d center_guess_px) {
  options.Check();
  CheckInput(std::isfinite(center_guess_px.x) && std::isfinite(center_guess_px.y),
             "FindRadialEdgePoints: center_guess_px must be finite");
  RimEdgePointsResult result;
  for (int r = 0; r < options.num_rays; ++r) {
    const double angle = 2 * CV_PI * r / options.num_rays;
    const cv::Point2d direction(std::cos(angle), std::sin(angle));
    const LineProfile profile =
        SampleLine(gray, center_guess_px + options.min_radius_px * direction,
                   center_guess_px + options.max_radius_px * direction, options.step_px);
    const std::vector<SubpixelEdge> edges = FindSubpixelEdges(options.edge, profile);
    if (edges.empty()) continue;
    const auto chosen =
        options.selection == RayEdgeSelection::kOutermost
            ? edges.end() - 1
            : std::max_element(edges.begin(), edges.end(), [](const SubpixelEdge& a, const SubpixelEdge& b) {
                return a.strength < b.strength;
              });
    result.points_px.push_back(chosen->point_px);
    result.strengths.push_back(chosen->strength);
  }
  result.success = static_cast<int>(result.points_px.size()) >= options.min_points;
  result.message = result.success ? "ok" : "too few edge points";
  return result;
}

void EllipseFitOptions::Check() const {
  CheckInput(min_points >= 5, "EllipseFitOptions.min_points must be >= 5");
  CheckInput(std::isfinite(min_axis_ratio) && min_axis_ratio >= 0 && min_axis_ratio <= 1,
             "EllipseFitOptions.min_axis_ratio must be in [0, 1]");
  CheckInput(max_outlier_rounds >= 0, "EllipseFitOptions.max_outlier_rounds must be >= 0");
  CheckInput(std::isfinite(outlier_min_distance_px) && outlier_min_distance_px > 0,
             "EllipseFitOptions.outlier_min_distance_px must be positive");
  CheckInput(std::isfinite(outlier_median_factor) && outlier_median_factor > 0,
             "EllipseFitOptions.outlier_median_factor must be positive");
}

EllipseFitResult FitEllipseToPoints(const EllipseFitOptions& options,
                                    const std::vector<cv::Point2d>& points_px) {
  options.Check();
  EllipseFitResult result;
  std::vector<cv::Point2d> points;
  for (const auto& p : points_px) {
    if (std::isfinite(p.x) && std::isfinite(p.y)) points.push_back(p);
  }
  // Each round re-selects inliers among all points, so that a point dropped while the fit was
  // still pulled by outliers can come back.
  std::vector<cv::Point2d> inliers = points;
  for (int round = 0;; ++round) {
    if (static_cast<int>(inliers.size()) < options.min_points) {
      result.message = "too few points";
      return result;
    }
    if (!FitOnce(options, inliers, &result)) {
      result.message = "degenerate ellipse";
      return result;
    }
    if (round == options.max_outlier_rounds) break;
    std::vector<double> distances;
    const SampsonDistanceTo distance(result);
    for (const auto& p : points) distances.push_back(distance(p));
    std::vector<double> sorted = distances;
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    const double max_distance = std::max(options.outlier_min_distance_px,
                                         options.outlier_median_factor * sorted[sorted.size() / 2]);
    std::vector<cv::Point2d> kept;
    for (size_t i = 0; i < points.size(); ++i) {
      if (distances[i] <= max_distance) kept.push_back(points[i]);
    }
    if (kept == inliers) break;
    inliers = std::move(kept);
  }
  double sum_squares = 0;
  const SampsonDistanceTo distance(result);
  for (const auto& p : inliers) sum_squares += distance(p) * distance(p);
  result.rms_distance_px = std::sqrt(sum_squares / inliers.size());
  result.num_inliers = static_cast<int>(inliers.size());
  result.success = true;
  result.message = "ok";
  return result;
}

}  // namespace drogue
