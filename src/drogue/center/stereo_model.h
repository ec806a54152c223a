// `stereo-model`: the coupling's center as the center of a 3D circle fitted to both images
// at once, in exact perspective. Beyond the paper: its eq. 2 and the ellipse baseline locate
// the drogue's outline, but the coupling (where the probe docks) lies behind the rim, so off
// the rig axis its image is displaced from the outline's by the parallax between the two.
//
// The prior is only "the coupling's opening is a dark disc on the drogue's axis" (a probe
// receptacle); no dimension or albedo of a particular drogue. Per frame, in the rectified
// ROI pair (depth/roi_pair.h):
// 1. the hole in the left ROI: dark blobs near its center are the first guesses, each refined
//    by rays, sub-pixel edges and an ellipse; the blob with the most ellipse inliers is the
//    hole (hole_finding.h); in a motion-blurred frame (motion_blur_anisotropy) its edges are
//    found again at their gradients' half-maximum middles (subpixel_edges.h);
// 2. the same in the right ROI, starting from the left center shifted by the disparity of a
//    ZNCC match of a patch around the left hole along its rows (match/row_zncc.h);
// 3. a circle in 3D fitted to the edge points of both images (circle_fit_3d.h), started from
//    the triangulated ellipse centers; it must explain both images (residual RMS, radius,
//    distance of its projection from each image's ellipse). Outside motion blur it is
//    fitted again with the edges wider than the others' (two steps merged by the blur: a
//    lit strip of the bore's wall, a glint beside the rim) on their sharper flanks
//    (hole_finding.h's SharperFlankEdges), which gives the center, sigma and normal.
// The drogue's outline (hole_finding.h; searched near the predicted outline box of
// CenterInput when there is one, its right-image rays from the left ROI center shifted by a
// ZNCC match of the whole reduced ROI; where the right finds another circle of the drogue,
// the left is searched again near it) gets the same 3D circle fit, held coaxial
// with the hole's circle (the coupling sits on the rim's axis): its center on the line
// through the hole's center along its normal. The axis is that normal, fixed by the parallax
// between the rim and the coupling as well as by the rim's shape (a free rim circle's normal
// is poorly fixed near frontal, and an outline partly lost against the background moves its
// center); the box of the outline circle's image is outline_box_px.
// The axis is reported only when it is known to a few degrees: from the outline when its
// fit succeeds with an RMS residual of at most max_outline_axis_rms_px (an outline fit with
// a larger RMS is pulled by background edges, and its center with it); otherwise from the
// hole circle's normal only if that normal's predicted 1-sigma error (its covariance, for
// correlated edge points as circle_fit_3d.h estimates them) is at most
// max_hole_axis_sigma_deg (a small hole's normal is poorly fixed by perspective, and its
// actual error exceeds the predicted sigma) and its edges are not blurred along one
// direction more than others (motion blur, max_hole_axis_blur_anisotropy); otherwise none.
// Frames the model does not explain (no dark blob, too few edge points, large residuals,
// left and right disagreeing) come out lost, not as a wrong center.
#pragma once

#include "drogue/center/circle_fit_3d.h"
#include "drogue/center/estimator.h"
#include "drogue/center/hole_finding.h"

namespace drogue {

struct StereoModelOptions {
  // Steps 1 and 2's image measurements (hole and outline ellipses).
  HoleFindingOptions hole;
  // Half side of the ZNCC patch around the left hole, per ellipse semi-axis, ratio.
  double patch_half_size_factor = 1.25;
  // Lost when the hole's best ZNCC in the right ROI is below this, [-1, 1].
  double min_zncc = 0.5;
  // The 3D circle fits (hole and outline).
  CircleFit3dOptions circle_fit;
  // Lost when the RMS residual of the hole fit's inliers exceeds this, px.
  double max_rms_px = 0.5;
  // Lost when the fitted hole circle, projected into either image, lies farther than this
  // from that image's ellipse (at its worst point), px: two different edges (a blob's, the
  // bore's far end) are several pixels apart, while a lit part of the bore or a glint seen
  // differently by the two cameras moves one image's edge of the same rim by about a pixel.
  double max_reprojection_px = 1.5;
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
  // ... and if its edges' blur anisotropy (EdgeBlurAnisotropy) in both images is at most
  // this, ratio: motion blur stretches the hole's ellipse alike in both images, which the
  // fit takes for a tilt its covariance does not see.
  double max_hole_axis_blur_anisotropy = 0.3;
  // A hole whose edges' blur anisotropy exceeds this in either image is motion-blurred,
  // ratio: the motion spreads its edges along it into ramps with flat gradient peaks, whose
  // vertex the profile's slopes move by pixels, so its edges are found again at their
  // half-maximum middles (subpixel_edges.h), and kept where that hole's circle fits.
  double motion_blur_anisotropy = 0.4;

  void Check() const;
};

// `stereo-model`. center_px is the hole circle's center projected into the raw left image
// (ProjectToLeft); center_in_left_mm that center; axis_in_left from the outline's center to
// the hole's, or the hole's normal, or none (the rule in the header's comment), away from
// the camera; sigma_px from the covariance of the center propagated through the
// projection and from the two images' vertical disagreement (circle_fit_3d.h); confidence
// from the inlier share and the residual RMS of the hole's edges as found; diagnostics the
// hole's left edge points (EdgeFitDiagnostics); outline_box_px the box of the outline circle's
// image in the raw left image (the extremes of its projected points, as the simulator's
// ProjectDrogueBoxes) when its RMS residual is at most max_outline_rms_px.
class StereoModelCenterEstimator : public CenterEstimator {
 public:
  explicit StereoModelCenterEstimator(const StereoModelOptions& options);
  bool NeedsDepth() const override { return false; }
  bool NeedsRoiPair() const override { return true; }
  bool MeasuresOutline() const override { return true; }
  CenterResult Estimate(const CenterInput& input) const override;

 private:
  StereoModelOptions options_;
};

}  // namespace drogue
