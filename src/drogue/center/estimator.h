// Center estimators behind one interface (DESIGN.md, "swappable algorithms"), so that the
// CLI's --method and the evaluation run every one of them on the same frames.
//
// Methods (CenterMethodNames()):
// - box: the center of the (compensated) tracking box; the paper's first baseline.
// - ellipse: an ellipse fitted to sub-pixel edge points of the drogue's outline; its
//   center. The paper's second baseline ("fitted center method").
// - paper-eq2: the paper's stage 2: double-Gaussian fits of the depth-map midlines, ring
//   edges, eq. 2 as printed.
// - paper: stages 2 and 3: the stage-2 edges refined on the image gradient near the
//   midlines with the densified midline points, then eq. 2 at full resolution.
// - paper-mirrored, paper-midpoint: stage 3 with eq. 2's weighting mirrored, or none (the
//   midpoint of the inner edges); see paper_center.h for why they exist.
// - stereo-model: ours, beyond the paper: a 3D circle fitted in exact perspective to the
//   coupling's dark hole in both rectified images; 3D center, axis, sigma (stereo_model.h).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <opencv2/core.hpp>

#include "drogue/camera/rectification.h"
#include "drogue/center/double_gaussian.h"
#include "drogue/center/ring_edges.h"
#include "drogue/depth/depth_map.h"
#include "drogue/depth/roi_pair.h"

namespace drogue {

// What the pipeline has computed for one frame, for an estimator to use.
struct CenterInput {
  const StereoRig& rig;
  const Rectification& rect;
  const cv::Mat& left_raw;        // full raw left image, CV_8UC1
  const cv::Mat& right_raw;       // full raw right image, CV_8UC1
  cv::Rect2d box_raw_px;          // the compensated ROI box, raw left pixels
  const RoiPair& roi;             // rectified ROI pair (built when the method needs it)
  const DepthMapResult& depth;    // depth map of the ROI (valid when the method needs depth)
  // The drogue outline's box predicted from the last frames, raw left px (none when
  // detecting): stereo-model starts its outline search there.
  std::optional<cv::Rect2d> expected_outline_box_px = std::nullopt;
};

// One midline of the paper's stages 2 and 3, for tests and the --debug pictures. Positions
// are along the midline from the ROI's corner.
struct MidlineFit {
  std::vector<cv::Point2d> profile_cells;  // stage 2: (cell, depth mm), zeros included
  DoubleGaussianFitResult fit;             // fitted to profile_cells
  RingEdges edges_cells;                   // stage-2 edges, cells
  std::vector<cv::Point2d> points_px;      // stage 3: gathered points (px, depth mm)
  RingEdges edges_px;                      // final edges, px
  double center_px = 0;                    // the eq. 2 (or variant) coordinate, px
  double grid_factor = 1;                  // px per cell
};

// What a method measured on the way to its center, for tests and the --debug pictures.
// The paper methods: the left image's two midlines (also when a later stage fails).
struct PaperDiagnostics {
  MidlineFit horizontal, vertical;
};
// The ellipse and stereo-model methods: the edge points of the ellipse or circle they fitted
// (stereo-model: the hole's left points), raw left pixels.
struct EdgeFitDiagnostics {
  std::vector<cv::Point2d> edge_points_px;
};
using CenterDiagnostics = std::variant<std::monostate, PaperDiagnostics, EdgeFitDiagnostics>;

struct CenterResult {
  bool success = false;
  std::string message;
  cv::Point2d center_px;                         // raw left image
  std::optional<cv::Point3d> center_in_left_mm;  // where the method gives 3D
  std::optional<cv::Vec3d> axis_in_left;
  double confidence = 0;                         // [0, 1]
  std::optional<double> sigma_px;                // predicted 1-sigma error per axis, px
  // The box of the drogue's outline as measured by the method (raw left pixels), where the
  // method measures the outline independently of the box's extent (stereo-model: a 3D
  // circle consistent in both images): stage 1 corrects the tracker's box with it.
  std::optional<cv::Rect2d> outline_box_px;
  CenterDiagnostics diagnostics;                 // the method's own, if it has any
};

class CenterEstimator {
 public:
  virtual ~CenterEstimator() = default;
  // Whether the pipeline must match the ROI pair and build the depth map for this method.
  virtual bool NeedsDepth() const = 0;
  // Whether the pipeline must build the rectified ROI pair (implied by NeedsDepth).
  virtual bool NeedsRoiPair() const = 0;
  // Whether a success can carry CenterResult::outline_box_px.
  virtual bool MeasuresOutline() const { return false; }
  virtual CenterResult Estimate(const CenterInput& input) const = 0;
};

const std::vector<std::string>& CenterMethodNames();

}  // namespace drogue
