#include "drogue/center/baselines.h"

#include <algorithm>
#include <cmath>

#include "drogue/util/error.h"

namespace drogue {

CenterResult BoxCenterEstimator::Estimate(const CenterInput& input) const {
  CenterResult result;
  const cv::Rect2d& box = input.box_raw_px;
  // A cv::Rect2d box's x is its first column's index, so its middle is at x + (w - 1) / 2.
  result.center_px = {box.x + (box.width - 1) / 2, box.y + (box.height - 1) / 2};
  result.confidence = 0.5;
  result.success = true;
  return result;
}

void EllipseCenterOptions::Check() const {
  CheckInput(min_radius_fraction > 0 && max_radius_fraction > min_radius_fraction,
             "ellipse: need 0 < min_radius_fraction < max_radius_fraction");
  CheckInput(num_rays >= 8, "ellipse: num_rays must be at least 8");
  CheckInput(min_edge_strength > 0, "ellipse: min_edge_strength must be positive");
  fit.Check();
}

EllipseCenterEstimator::EllipseCenterEstimator(const EllipseCenterOptions& options)
    : options_(options) {
  options_.Check();
}

CenterResult EllipseCenterEstimator::Estimate(const CenterInput& input) const {
  CenterResult result;
  const cv::Rect2d& box = input.box_raw_px;
  RadialEdgeOptions rays;
  rays.min_radius_px = options_.min_radius_fraction * std::min(box.width, box.height) / 2;
  rays.max_radius_px = options_.max_radius_fraction * std::max(box.width, box.height) / 2;
  rays.num_rays = options_.num_rays;
  rays.selection = RayEdgeSelection::kOutermost;
  rays.edge.min_strength = options_.min_edge_strength;
  const cv::Point2d guess(box.x + (box.width - 1) / 2, box.y + (box.height - 1) / 2);
  const RimEdgePointsResult points = FindRadialEdgePoints(rays, input.left_raw, guess);
  if (!points.success) {
    result.message = "ellipse: " + points.message;
    return result;
  }
  const EllipseFitResult fit = FitEllipseToPoints(options_.fit, points.points_px);
  if (!fit.success) {
    result.message = "ellipse: " + fit.message;
    return result;
  }
  result.center_px = fit.center_px;
  result.diagnostics = EdgeFitDiagnostics{points.points_px};
  // Confidence: the share of rays that gave an inlier edge point.
  result.confidence = std::clamp(static_cast<double>(fit.num_inliers) / options_.num_rays, 0.0, 1.0);
  result.success = true;
  return result;
}

}  // namespace drogue
