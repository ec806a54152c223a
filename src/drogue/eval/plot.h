// Figures of the experiment (eval/experiment.h), after the paper's Fig. 3-5, as PNG files.
//
// Charts are drawn by gnuplot (Debian gnuplot-nox, pngcairo terminal): each writes NAME.dat
// and NAME.gp beside NAME.png and runs `gnuplot NAME.gp` in that directory. Without gnuplot
// the chart functions write nothing and return false; the caller notes it and goes on.
// The center overlay is drawn with OpenCV and needs no gnuplot.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "drogue/center/estimator.h"
#include "drogue/depth/depth_map.h"
#include "drogue/eval/experiment.h"
#include "drogue/eval/robustness.h"

namespace drogue {

// Whether `gnuplot` runs (checked once per process).
bool GnuplotAvailable();

// Writes DIR/NAME.dat and DIR/NAME.gp (`script` after a 900x600 PNG terminal writing
// NAME.png) and runs gnuplot on them in DIR; false without gnuplot or when it fails.
bool RunGnuplot(const std::string& dir, const std::string& name, const std::string& data,
                const std::string& script);

// Radial RMS error (px) against lateral displacement (bin centers, mm), one line per method.
// Writes DIR/error_vs_displacement.png. Returns false (and writes nothing) without gnuplot.
bool PlotErrorVsDisplacement(const std::string& dir,
                             const std::vector<MethodDisplacement>& displacement);

// The breakdown of one sweep factor (eval/robustness.h): above, each method's radial RMS
// error (px, log scale) against the level; below, its lost rate (%). One curve per method;
// the level axis runs from mild to severe (reversed where the levels fall, as JPEG quality).
// Writes DIR/breakdown_FACTOR.png. Returns false (and writes nothing) without gnuplot.
bool PlotBreakdown(const std::string& dir, const FactorBreakdown& breakdown);

// The depth map as an image (cells, mm; no-point cells blank), like the paper's Fig. 3.
// Writes DIR/depth_map.png. Returns false without gnuplot or for an empty map.
bool PlotDepthMap(const std::string& dir, const DepthMapResult& depth);

// A midline's depth samples with the fitted double Gaussian and the stage-2 ring edges
// (cells), like the paper's Fig. 4. Writes DIR/NAME.png. Returns false without gnuplot or
// without samples.
bool PlotMidlineFit(const std::string& dir, const std::string& name, const std::string& title,
                    const MidlineFit& midline);

// A crop of `image` (8-bit gray) around `crop_px`, enlarged `scale` times, with the
// ground-truth center (white cross) and each method's center (colored cross, legend), like
// the paper's Fig. 5. Throws InputError naming the path if it cannot be written.
void DrawCenterOverlay(const std::string& path, const cv::Mat& image, const cv::Rect& crop_px,
                       int scale, const cv::Point2d& truth_px,
                       const std::vector<std::pair<std::string, cv::Point2d>>& centers_px);

}  // namespace drogue
