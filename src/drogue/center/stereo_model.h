// `stereo-model`: the coupling's center as the center of a 3D circle fitted to both images
// at once, in exact perspective. Beyond the paper: its eq. 2 and the ellipse baseline locate
// the drogue's outline, but the coupling (where the probe docks) lies 120 mm behind the rim,
// so off the rig axis its image is displaced from the outline's by 15-30 px at 2 m.
//
// The prior is only "the coupling's opening is a dark disc on the drogue's axis" (a probe
// receptacle); no dimension or albedo of a particular drogue. Per frame, in the rectified
// ROI pair (depth/roi_pair.h):
// 1. the dark blobs near the left ROI's center (center-surround contrast at a scale of ~1/40
//    of the ROI) are the first guesses; rays from the guess, on each the first dark-to-bright
//    sub-pixel edge (subpixel_edges.h), an ellipse with outlier rejection (ellipse.h), its center
//    as the next guess, a few times; the blob with the most ellipse inliers is the hole;
// 2. the same in the right ROI, starting from the left center shifted by the disparity of a
//    ZNCC match of a patch around the left hole along its rows;
// 3. a circle in 3D (center C, unit normal n, radius r; rectified left frame, mm) fitted to
//    the edge points of both images with Ceres (Huber loss): an edge point's ray from its
//    camera center O_k is cut with the circle's plane, X = O_k + t d, t = n.(C - O_k) / n.d,
//    and its residual is (|X - C| - r) f / Z_X, about pixels. The image of a circle's
//    center is not its ellipse's center; the model has no such approximation.
// The drogue's outline (the edge nearest to the ROI box's inscribed ellipse on rays from the
// ROI center) gets the same 3D circle fit; the axis is the direction from the outline's
// center to the hole's, and the box of the outline circle's image is outline_box_px.
// The axis is reported only when it is known to a few degrees: from the outline when its
// fit succeeds with an RMS residual of at most max_outline_axis_rms_px; otherwise from the
// hole circle's normal only if that normal's predicted 1-sigma error (its covariance,
// scaled like sigma_px for correlated edge points) is at most max_hole_axis_sigma_deg;
// otherwise none. A 30 mm hole's normal is poorly fixed by perspective: unchecked, it was
// 26 deg off on a frame of the hard suite, and its actual error is typically 3 times the
// predicted sigma (hard suite: 1.1-4.8 times, 12-16 times on the two worst frames, whose
// sigmas the bound rejects); the accepted normals there were within 2.4 deg. An outline fit
// with a 1-2 px RMS is usually pulled by background edges, its center by several mm: axis
// errors of 4-8 deg on the hard suite, which max_outline_axis_rms_px = 1 px leaves out
// (hard suite, full pipeline: axis RMS 2.2 -> 1.4 deg, max 7.9 -> 5.5 deg, 3 of 40 ok frames
// without an axis; the fallback normals were 0.6-2.3 deg off).
// Frames the model does not explain (no dark blob, too few edge points, large residuals,
// left and right disagreeing) come out lost, not as a wrong center.
#pragma once

#include "drogue/center/ellipse.h"
#include "drogue/center/estimator.h"

namespace drogue {

struct StereoModelOptions {
  // A dark blob must be this much darker than its surround (center-surround contrast), gray
  // levels.
  double min_blob_contrast = 15;
  // The strongest this many blobs are tried; the one an ellipse fits best is the hole, count.
  int max_blob_candidates = 8;
  // Sigma of the Gaussian blur that finds the dark blob, fraction of the ROI's smaller side.
  double blob_blur_fraction = 1.0 / 40;
  // The blob is searched in this central part of the left ROI, fraction of each side.
  double blob_search_fraction = 0.6;
  // Rays of the hole's edge search, count, evenly spaced in angle.
  int num_rays = 90;
  // Rays of the hole's edge search start at this distance from the guess, px ...
  double hole_min_radius_px = 2;
  // ... and end at this fraction of the left ROI's smaller half-side.
  double hole_max_radius_fraction = 0.3;
  // Guess -> rays -> ellipse -> guess rounds per image, count.
  int hole_iterations = 3;
  // An edge must be at least this strong, gray levels per pixel ...
  double min_edge_strength = 5;
  // ... and at least this fraction of the ray's strongest edge of the same polarity, ratio.
  double min_relative_strength = 0.3;
  // Gaussian smoothing of the ray profiles before differentiating, px.
  double edge_smoothing_px = 1.0;
  // Ellipse fits (hole and outline, each image) and their outlier rejection.
  EllipseFitOptions ellipse;
  // Fewer ellipse inliers than this share of the rays in either image is a lost frame, ratio.
  double min_inlier_fraction = 0.5;
  // Half side of the ZNCC patch around the left hole, per ellipse semi-axis, ratio.
  double patch_half_size_factor = 1.25;
  // Lost when the hole's best ZNCC in the right ROI is below this, [-1, 1].
  double min_zncc = 0.5;
  // Huber scale of the 3D circle fits, px.
  double huber_px = 0.5;
  // Length along an edge over which the edge points' errors are correlated (the image blur
  // and the profile smoothing), px. The covariance treats residuals as independent; with
  // rays closer than this it is scaled by length / spacing, so sigma_px is not optimistic.
  double edge_correlation_px = 3.0;
  // Lost when the RMS residual of the hole fit's inliers exceeds this, px.
  double max_rms_px = 0.5;
  // Lost when the fitted hole circle, projected into either image, lies farther than this
  // from that image's ellipse (at its worst point), px.
  double max_reprojection_px = 1.0;
  // Plausible hole radius, mm.
  double min_hole_radius_mm = 2;
  double max_hole_radius_mm = 150;
  // The outline's 3D circle gives the outline box only if its RMS residual is at most this,
  // px ...
  double max_outline_rms_px = 2.0;
  // ... and the axis only if at most this, px.
  double max_outline_axis_rms_px = 1.0;
  // Without the outline, the hole's normal is the axis only if its predicted 1-sigma error
  // is at most this, degrees (3 sigma: 3 deg).
  double max_hole_axis_sigma_deg = 1.0;
  // The outline is searched near the ellipse inscribed in the ROI scaled by this (the box
  // around the drogue plus the pipeline's compensation margin), ratio ...
  double outline_box_fraction = 0.92;
  // ... on rays from the ROI center, between these fractions of the ROI's smaller / larger
  // half-side.
  double outline_min_radius_fraction = 0.6;
  double outline_max_radius_fraction = 1.15;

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
  cv::Matx33d center_covariance_mm2 = cv::Matx33d::zeros();  // scaled by the residual variance
  // Predicted 1-sigma angle error of normal_rect in its worst direction (the same
  // covariance), degrees.
  double normal_sigma_deg = 0;
};

// Fits the circle of the header's step 3 to `left_px` and `right_px` (rectified pixels of
// each camera; the right camera center is at (+baseline_mm, 0, 0) of the rectified left
// frame), starting from `initial_center_rect_mm`, normal (0, 0, 1) and `initial_radius_mm`.
// Points far from the fit are dropped and the fit repeated (twice at most). Fails when
// Ceres does not converge or the result is not finite.
CircleFit3d FitCircle3d(const Rectification& rect, const std::vector<cv::Point2d>& left_px,
                        const std::vector<cv::Point2d>& right_px,
                        const cv::Vec3d& initial_center_rect_mm, double initial_radius_mm,
                        double huber_px);

// `stereo-model`. center_px is the hole circle's center projected into the raw left image
// (ProjectToLeft); center_in_left_mm that center; axis_in_left from the outline's center to
// the hole's, or the hole's normal, or none (the rule in the header's comment), away from
// the camera; sigma_px from the covariance of the center propagated through the
// projection; confidence from the inlier share and the residual RMS; edge_points_px the
// hole's left edge points, raw left pixels; outline_box_px the box of the outline circle's
// image in the raw left image (the extremes of its projected points, as the simulator's
// ProjectDrogueBoxes) when its RMS residual is at most max_outline_rms_px.
class StereoModelCenterEstimator : public CenterEstimator {
 public:
  explicit StereoModelCenterEstimator(const StereoModelOptions& options);
  bool NeedsDepth() const override { return false; }
  bool NeedsRoiPair() const override { return true; }
  CenterResult Estimate(const CenterInput& input) const override;

 private:
  StereoModelOptions options_;
};

}  // namespace drogue
