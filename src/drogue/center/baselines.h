// The two baselines the paper compares against (section 3.3): the tracking box's center
// and the fitted ellipse's center ("the accuracy of the tracking frame center method and
// the fitted center method").
#pragma once

#include "drogue/center/ellipse.h"
#include "drogue/center/estimator.h"

namespace drogue {

// `box`: the center of the compensated ROI box, raw left pixels. Never needs depth.
class BoxCenterEstimator : public CenterEstimator {
 public:
  bool NeedsDepth() const override { return false; }
  bool NeedsRoiPair() const override { return false; }
  CenterResult Estimate(const CenterInput& input) const override;
};

struct EllipseCenterOptions {
  // Rays from the box center search the drogue's outline between these fractions of the
  // box's half-size (the outline of a box around the drogue is near 1).
  double min_radius_fraction = 0.6;   // of min(w, h) / 2
  double max_radius_fraction = 1.15;  // of max(w, h) / 2
  int num_rays = 90;                  // count
  double min_edge_strength = 6;       // gray levels per pixel
  EllipseFitOptions fit;

  void Check() const;
};

// `ellipse`: the outermost strong edge on rays from the box center (the drogue's outline
// against the background), an ellipse fitted to those points with outlier rejection, and
// its center, in the raw left image. It gives no outline_box_px: its outermost edge is
// searched within the box it is given, so feeding it back to the tracker would grow the box
// into the background frame after frame.
class EllipseCenterEstimator : public CenterEstimator {
 public:
  explicit EllipseCenterEstimator(const EllipseCenterOptions& options);
  bool NeedsDepth() const override { return false; }
  bool NeedsRoiPair() const override { return false; }
  CenterResult Estimate(const CenterInput& input) const override;

 private:
  EllipseCenterOptions options_;
};

}  // namespace drogue
