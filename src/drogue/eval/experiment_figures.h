// The figures of the experiment (eval/experiment.h), drawn with eval/plot.h into OUT:
// - error_vs_displacement.png: each method's radial RMS error per displacement bin;
// - of the frame with the largest lateral displacement (where the methods differ most), the
//   paper method run on the ground-truth box: its debug pictures (frame_debug/), depth map
//   (depth_map.png, the paper's Fig. 3) and midline fits (midline_horizontal.png,
//   midline_vertical.png, Fig. 4);
// - every method's center on that frame with the ground truth (Fig. 5):
//   center_overlay_drogue.png over the drogue's box, center_overlay.png zoomed on the ground
//   truth, wide enough to show the largest error (at least 13 px, at most the box).
// The charts need gnuplot; without it they are skipped with a note.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "drogue/dataset/dataset.h"
#include "drogue/dataset/results.h"
#include "drogue/eval/experiment.h"

namespace drogue {

// Writes the figures above into options.out_dir for options.methods' `results` on `dataset`
// (`rig_axis_mm` as in ErrorByDisplacement). Returns the paths written, in the order above;
// adds to `notes` what it could not draw.
std::vector<std::string> WriteExperimentFigures(const ExperimentOptions& options,
                                                const Dataset& dataset,
                                                const std::vector<FrameResult>& results,
                                                const std::vector<MethodDisplacement>& displacement,
                                                const cv::Point2d& rig_axis_mm,
                                                std::vector<std::string>& notes);

}  // namespace drogue
