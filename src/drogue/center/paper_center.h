// The paper's center estimator: stage 2 (section 2.2) and stage 3 (section 2.3).
//
// Segmentation (section 2.1: "the depth values of the useless regions other than the ring
// cone are all set to zero. A suitable threshold t divides it out"), on the points' depths:
// the drogue's front (its rim plane) is the depth_quantile of the points' depths, its back
// (the coupling face) drogue_depth_mm behind it (the paper's prior of its cone, Z = 12 cm);
// the ring cone's points are those more than t = ring_depth_margin * drogue_depth_mm behind
// the front and before the back. Points in front are the front layer, behind the back layer.
// A target whose points span less than min_ring_depth_span_mm in depth (flat) has no layers:
// every point is on the ring. (The gray-level mask of depth/segmentation.h runs before.)
//
// Stage 2. Along the horizontal and the vertical midline of the ROI's depth map, the
// profile is the ring cone's points' depth map averaged over (2 * band_cells + 1)^2 cells
// around each position, zeros included: an occupancy-weighted depth (the paper fits the raw
// midline, but a map of ~1000 matches over ~150x150 cells is mostly empty, and a
// least-squares Gaussian then locks onto single cells). The profile crosses the ring cone
// twice and has two bumps. A double Gaussian is fitted to it (double_gaussian.h), the ring
// edges X1..X4 (Y1..Y4) are read off at mean -/+ k sigma (ring_edges.h), and eq. 2 gives the
// center (paper_eq2.h), in rectified left pixels; it is mapped back to raw left pixels
// exactly. A stage-2 fit that fails loses the frame for paper-eq2 only.
//
// Stage 3. Where the paper is vague, we chose (and say so here):
// - "we can extract the matching points of the dense cone near the center line": the rows
//   (columns) around each midline are matched again, densely (every pixel, ZNCC along the
//   epipolar rows within the drogue's depth layers, match/row_zncc.h), and join the feature
//   matches there;
// - "neighborhood X_range = 3, Y_range = 9": the horizontal midline gathers the points
//   within +-x_range_cells depth-map cells (the paper's map is at half resolution) of it,
//   the vertical one those within +-y_range_cells, at full resolution;
// - "the derivative of the absolute value of the gradient is a fixed value ... perform the
//   region fitting to compensate the sparse point set": along a midline the ring cone's
//   depth gradient is regular: in disparity (inverse depth) the rim plane, the coupling face
//   and the cone's generator are straight lines along a midline through the axis. So each
//   side's ring-cone points get a straight line, and so do the front layer (the rim plane)
//   and the back layer (the coupling face) over the wider +-y_range_cells band;
// - "select the matching point closest to the outer side of the inner and outer ring edges
//   as the Gaussian peak and valley junction point": the junctions of these lines are the
//   edges (the wall meets the rim plane at the outer edge, the face at the inner one),
//   refined to sub-pixel by fitting the whole side's profile around them; no match needs to
//   lie at the edge itself;
// - no image-intensity edge: the gradient the paper names is the depth's, and a drogue's
//   painted bands need not end where its surfaces do;
// - a target without depth layers (flat) has no ring cone to fit: stage 3 fails on it;
// - eq. 2 is then solved on these sub-pixel edges with grid factor 1 (px), its -1/+1/+2
//   terms kept as printed.
//
// The 3D point (the paper triangulates what it finds in both images): the same stages run on
// the right view of the depth map (the points at their right-image positions, depth_map.h)
// and the right ROI image; the left and right centers (rectified) are triangulated at their
// mean row when the rows agree within max_row_disagreement_px. center_px is the left
// center's alone; a frame whose right view fails keeps it and has no center_in_left_mm.
//
// The weighting. Eq. 2 as printed puts the center nearer the thicker side of the ring.
// kMirrored weights by the other side (nearer the thinner one), kMidpoint takes the middle
// of the inner edges; the `offsets` scenario measures which one the geometry supports
// (README, "Eq. 2 against the geometry").
#pragma once

#include "drogue/center/double_gaussian.h"
#include "drogue/center/estimator.h"
#include "drogue/center/ring_edges.h"

namespace drogue {

struct PaperCenterOptions {
  enum class Weighting { kPrinted, kMirrored, kMidpoint };
  Weighting weighting = Weighting::kPrinted;  // which form of eq. 2
  bool stage3 = true;                // refine with stage 3 (false: the stage-2 result)
  int band_cells = 10;               // stage 2: half-width of the averaging box, cells
  // Stage 2: edges at mean -/+ this * sigma: the least-squares Gaussian of a flat band
  // (ring_edges.h), since FitDoubleGaussian is a least-squares fit.
  double edge_sigmas = kLeastSquaresBandHalfWidthSigmas;
  DoubleGaussianFitOptions fit;      // stage 2 fit
  int x_range_cells = 3;             // stage 3: half-width of the horizontal midline band, cells
  int y_range_cells = 9;             // stage 3: half-width of the vertical midline band, cells
  // Segmentation on depth (above).
  double depth_quantile = 0.05;      // the front's quantile of the points' depths, [0, 0.5)
  double drogue_depth_mm = 120;      // rim plane to coupling face, mm
  double ring_depth_margin = 0.1;    // t as a share of drogue_depth_mm, [0, 0.5)
  double min_ring_depth_span_mm = 20;  // depth span of a layered target, mm
  // Stage 3's dense matches near the midlines (paper_center.cc, DenseMidlineMatches): patch
  // half-size, px; lowest ZNCC kept.
  int dense_patch_half_px = 4;
  double dense_min_zncc = 0.8;
  // Stage 3's lines and junctions (paper_center.cc, Stage3Edges): a side's wall needs this
  // many points spanning this far along the midline, px; residuals within this are never
  // rejected as strays, px of disparity; the side profile's residuals are capped here, px
  // of disparity; and its junctions are sought this far around the lines' crossings, px.
  int min_wall_points = 4;
  double min_wall_span_px = 6;
  double disparity_noise_px = 0.3;
  double profile_cap_px = 1.0;
  double refine_px = 4;
  // 3D: left and right centers whose rows differ by more than this give no 3D point, px.
  double max_row_disagreement_px = 3;

  void Check() const;
};

class PaperCenterEstimator : public CenterEstimator {
 public:
  explicit PaperCenterEstimator(const PaperCenterOptions& options);
  bool NeedsDepth() const override { return true; }
  bool NeedsRoiPair() const override { return true; }
  CenterResult Estimate(const CenterInput& input) const override;

 private:
  PaperCenterOptions options_;
};

// The eq. 2 form of `weighting` on edges given in units of `grid_factor` pixels from the
// corner at `box_origin_px`.
double WeightedCenter(PaperCenterOptions::Weighting weighting, const RingEdges& edges,
                      double box_origin_px, double grid_factor);

}  // namespace drogue
