// The `ellipse` baseline's math: the drogue's rim seen in one image is an ellipse whose
// center is taken as the drogue's center. Edge points are found along rays cast from a
// guess of the center (sub-pixel, with drogue/center/subpixel_edges.h), and an ellipse is
// fitted to them with outlier rejection. Pixel convention of drogue/camera/stereo_rig.h.
//
// Note: the center of the imaged rim ellipse is not the image of the rim circle's center
// under perspective; the baseline accepts that bias.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "drogue/center/subpixel_edges.h"

namespace drogue {

enum class RayEdgeSelection {
  kStrongest,  // the edge with the largest gradient magnitude on the ray
  kOutermost,  // the edge farthest from the guess
};

struct RadialEdgeOptions {
  // Rays are searched between these distances from the guess, pixels.
  double min_radius_px = 5;
  double max_radius_px = 100;
  // Number of rays, evenly spaced in angle, the first along +u.
  int num_rays = 64;
  // Sampling step along a ray, pixels.
  double step_px = 1.0;
  // Which edge of a ray is kept (among those passing `edge`'s strength and polarity;
  // polarity is seen walking outwards: kBrightToDark for a bright rim on a dark background).
  RayEdgeSelection selection = RayEdgeSelection::kStrongest;
  SubpixelEdgeOptions edge;
  // Fewer edge points than this is a failure, count (an ellipse needs 5).
  int min_points = 5;
  void Check() const;
};

struct RimEdgePointsResult {
  bool success = false;
  std::string message;
  std::vector<cv::Point2d> points_px;  // one per ray that has an edge, image pixels
  std::vector<double> strengths;       // their gradient magnitudes, gray levels per pixel
};

// One sub-pixel edge point per ray from `center_guess_px`, selected as in `options`.
RimEdgePointsResult FindRadialEdgePoints(const RadialEdgeOptions& options, const cv::Mat& gray,
                                         cv::Point2d center_guess_px);

enum class EllipseFitMethod {
  kDirect,  // cv::fitEllipseDirect (Fitzgibbon's direct least squares, always an ellipse)
  kAms,     // cv::fitEllipseAMS (approximate mean square)
};

struct EllipseFitOptions {
  EllipseFitMethod method = EllipseFitMethod::kDirect;
  // Fewer (inlier) points than this is a failure, count; at least 5.
  int min_points = 6;
  // A fit whose minor / major semi-axis is below this is degenerate (near a line; a rim
  // tilted by 84 degrees), ratio.
  double min_axis_ratio = 0.1;
  // Rounds of outlier rejection after the first fit, at most, count (0 = none); rounds stop
  // early when the inliers no longer change.
  int max_outlier_rounds = 10;
  // A point is an outlier when its distance to the current ellipse exceeds
  // max(outlier_min_distance_px, outlier_median_factor * median distance of all points):
  // pixels, ratio (4.5 medians of |d| is 3 sigma for Gaussian distances).
  double outlier_min_distance_px = 0.5;
  double outlier_median_factor = 4.5;
  void Check() const;
};

struct EllipseFitResult {
  bool success = false;
  std::string message;
  cv::Point2d center_px;
  double semi_axis1_px = 0;  // along angle_deg
  double semi_axis2_px = 0;  // perpendicular to it
  double angle_deg = 0;      // of the first axis from +u towards +v, degrees
  double rms_distance_px = 0;  // of the inliers to the ellipse, pixels
  int num_inliers = 0;
};

// First-order geometric (Sampson) distance of `p` to the ellipse `e`: |F(p)| / |grad F(p)|
// with F = (x'/a)^2 + (y'/b)^2 - 1 in the ellipse's frame, pixels; accurate near the ellipse.
double SampsonDistance(const EllipseFitResult& e, cv::Point2d p);

// SampsonDistance to one ellipse, its frame computed once for many points.
class SampsonDistanceTo {
 public:
  explicit SampsonDistanceTo(const EllipseFitResult& e);
  double operator()(cv::Point2d p) const;

 private:
  cv::Point2d center_px_;
  double cos_ = 1, sin_ = 0, a2_ = 1, b2_ = 1;  // axis direction; squared semi-axes, px^2
};

// Fits an ellipse to `points_px`, then repeatedly refits to the points near the last fit,
// measuring distances with SampsonDistance.
EllipseFitResult FitEllipseToPoints(const EllipseFitOptions& options,
                                    const std::vector<cv::Point2d>& points_px);

}  // namespace drogue
