// The stage-by-stage error budget of the paper's methods (issue 11): each intermediate of
// stages 2-3 against the simulator's exact truth (sim/stage_truth.h), so that the error of
// the center can be traced to the stage that makes it.
//
// For every frame a method has a result with a box for and the ground truth of, the method
// runs again on that box (LocateOptions::compensate off: the box is already the ROI; no
// depth hint, so in the full pipeline the right ROI may be wider than in the run itself)
// and is scored:
// - matching: stereo matches per frame and points kept in the depth map (segmented and
//   gated); of the kept points, the share whose disparity is within kInlierDisparityPx of
//   the truth at their left pixel, and the share on each surface label;
// - depth map: wall coverage, the share of the true ring-cone columns (X1..X2 and X3..X4)
//   of the depth map's middle row (column) whose band of 2 * band_cells + 1 cells across
//   the midline holds at least one point;
// - ring edges: RMS of the found X1..X4 (Y1..Y4) against the truth on the same line, outer
//   (X1, X4) and inner (X2, X3) apart, for stage 2 (the depth map's middle row and column)
//   and stage 3 (the ROI's middle row and column);
// - eq. 2: the RMS error of the method's weighting applied to the TRUE edges on the row and
//   column through the true center (the formula's own error), beside the RMS error of the
//   center found (the re-run's; what the edges add), and the frames lost in the re-run.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "drogue/dataset/dataset.h"
#include "drogue/dataset/results.h"
#include "drogue/sim/scenario.h"
#include "drogue/sim/stage_truth.h"

namespace drogue {

inline constexpr double kInlierDisparityPx = 0.5;

// RMS over the horizontal (u, X) and vertical (v, Y) midline; absent without samples.
struct AxisRms {
  std::optional<double> horizontal_px, vertical_px;
};

struct StageBudget {
  std::string method;
  int frames = 0;                  // frames scored
  double matches_per_frame = 0;    // stereo matches (input of the depth map), mean
  double points_per_frame = 0;     // points kept in the depth map, mean
  std::optional<double> inlier_rate;                  // of the kept points
  std::vector<double> label_share = std::vector<double>(kNumSurfaceLabels, 0.0);  // of kept points, by SurfaceLabel
  AxisRms wall_coverage;           // mean share, [0, 1] (in the _px fields)
  AxisRms stage2_outer, stage2_inner, stage3_outer, stage3_inner;  // edge RMS, px
  int stage2_frames = 0, stage3_frames = 0;  // frames with edges of both midlines
  AxisRms eq2_true_edges;          // center error with the true edges, RMS px (u, v)
  AxisRms found;                   // center error of the re-run, RMS px (u, v)
  int lost = 0;                    // frames the re-run lost
};

// The budget of each paper-family method of `methods` (paper-eq2, paper, paper-mirrored,
// paper-midpoint; others are skipped) on the dataset rendered from `scenario` (frame ids
// are scenario indices).
std::vector<StageBudget> ComputeStageBudget(const Scenario& scenario, const Dataset& dataset,
                                            const std::vector<FrameResult>& results,
                                            const std::vector<std::string>& methods);

std::string FormatStageBudgetTable(const std::vector<StageBudget>& budget);

// The paper's Fig. 4 against the truth for one result (a paper-family method's frame, run
// again as above): per midline, the stage-2 profile with its double Gaussian, and the
// stage-2, stage-3 and true ring edges, in rectified left px along the line (the truth on
// each stage's own line). Writes DIR/fig4_FRAME_METHOD_horizontal.png and _vertical.png
// (gnuplot) and returns their paths; none without gnuplot or the frame's truth.
std::vector<std::string> PlotMidlinesAgainstTruth(const Scenario& scenario, const Dataset& dataset,
                                                  const FrameResult& result,
                                                  const std::string& dir);

}  // namespace drogue
