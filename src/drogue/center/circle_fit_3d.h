// A circle in 3D fitted to its edge points in both images of the rectified pair, in exact
// perspective (the stereo-model's step 3, stereo_model.h).
//
// Frame: the rectified left camera frame, mm (camera/rectification.h); the left camera center
// is at the origin, the right one at (+baseline_mm, 0, 0), both with focal length f and
// principal point (cx, cy). The circle is its center C, unit normal n and radius r. An edge
// point's ray from its camera center O, X = O + t d with d = ((u - cx) / f, (v - cy) / f, 1),
// is cut with the circle's plane, t = n.(C - O) / n.d; its residual is the in-plane distance
// of X from the circle, (|X - C| - r) f / Z_X, about pixels. The image of a circle's center is
// not its ellipse's center; the model makes no such approximation.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "drogue/camera/rectification.h"

namespace drogue {

struct CircleFit3dOptions {
  // Huber scale of the residuals, px.
  double huber_px = 0.5;
  // Ceres stops when a step would change the parameters (mm) by less than this times their
  // norm, ratio (Ceres's default).
  double parameter_tolerance = 1e-8;
  // With an axis point: weight of the center's distance from the axis (in pixels at the
  // point's depth) against one edge point's residual; large, so that it is nearly a
  // constraint.
  double on_axis_weight = 100;

  void Check() const;
};

// One 3D circle fitted to edge points of the rectified pair (rectified left frame, mm).
struct CircleFit3d {
  bool success = false;
  std::string message;
  cv::Vec3d center_rect_mm;
  cv::Vec3d normal_rect;  // unit, pointing away from the cameras (n_z > 0)
  double radius_mm = 0;
  int num_inliers = 0;  // edge points kept (both images), count
  double rms_px = 0;    // of the inliers' unrobustified residuals, px
  // How many neighbouring edge points share one error, at least 1: the inliers' residual
  // power at the harmonics 3 to 6 of their angle around the circle (which no parameter of
  // the circle absorbs) over their variance, the mean of both images. Independent residuals
  // have a flat spectrum, 1; blur, glints and shading bend the edge over many points at once,
  // and the center's error is that bending's power at the first harmonic, which the fit
  // absorbs and its neighbours estimate.
  double residual_correlation = 1;
  // The left image's inliers' mean offset from the circle along the rectified vertical minus
  // the right image's, px: two rectified images see a circle at the same rows, so no circle
  // explains this offset; it is the part of the images' errors that differs between them.
  double vertical_disagreement_px = 0;
  // Covariance of center_rect_mm: Ceres's (the inverse of J^T J of the robustified residuals
  // at the solution) times the residual variance, sum of squares / (inliers - 6), times
  // residual_correlation, mm^2.
  cv::Matx33d center_covariance_mm2 = cv::Matx33d::zeros();
  // Predicted 1-sigma angle error of normal_rect in its worst direction (the same
  // covariance), degrees.
  double normal_sigma_deg = 0;
};

// Fits the circle to `left_px` and `right_px` (rectified pixels of each camera) with Ceres
// (Huber loss), starting from `initial_center_rect_mm`, normal (0, 0, 1) and
// `initial_radius_mm`; the normal is parametrised as (tilt_x, tilt_y, 1) / |.|, so it cannot
// lie in the image plane. With `axis_point_rect_mm`, the circle is held coaxial with that
// point: its center on the line through it along its normal (on_axis_weight), as the rim
// of a drogue is with its coupling; the normal is then fixed by the parallax between the
// two as well as by the circle's shape. After a fit, points beyond max(2 huber_px, 4.5 median residuals)
// are dropped and the fit repeated (twice at most). Fails with fewer than 12
// (inlier) points, when Ceres does not converge, or when the result is not a finite circle
// in front of the cameras or has no covariance.
CircleFit3d FitCircle3d(const CircleFit3dOptions& options, const Rectification& rect,
                        const std::vector<cv::Point2d>& left_px,
                        const std::vector<cv::Point2d>& right_px,
                        const cv::Vec3d& initial_center_rect_mm, double initial_radius_mm,
                        const std::optional<cv::Vec3d>& axis_point_rect_mm = std::nullopt);

// `count` points evenly spaced on the circle (center, normal, radius of `circle`), rectified
// left frame, mm.
std::vector<cv::Vec3d> CirclePoints(const CircleFit3d& circle, int count);

// Rectified pixel of `point_rect_mm` in the camera centered at `origin_rect_mm` (rectified
// left frame, mm; the right camera at (+baseline_mm, 0, 0)).
cv::Point2d ProjectRectified(const Rectification& rect, const cv::Vec3d& origin_rect_mm,
                             const cv::Vec3d& point_rect_mm);

}  // namespace drogue
