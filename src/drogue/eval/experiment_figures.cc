#include "drogue/eval/experiment_figures.h"

#include <algorithm>
#include <cmath>

#include "drogue/eval/groundtruth_box.h"
#include "drogue/eval/plot.h"
#include "drogue/pipeline/debug_images.h"
#include "drogue/pipeline/locator.h"

namespace drogue {
namespace {

// Fig. 3 and 4: the paper method's debug pictures, depth map and midline fits on `box`.
void WriteLocateFigures(const std::string& out, const Dataset& dataset,
                        const Dataset::Frame& frame, const cv::Rect2d& box,
                        std::vector<std::string>& plots, std::vector<std::string>& notes) {
  LocateOptions locate;
  locate.method = "paper";
  const LocateResult located = Locator(locate, dataset.rig()).Locate(frame.left, frame.right, box);
  WriteDebugImages(out + "/frame_debug", located);
  plots.push_back(out + "/frame_debug");
  const std::string frame_name = "frame " + std::to_string(frame.id);
  if (!GnuplotAvailable()) {
    notes.push_back("gnuplot not found: error_vs_displacement.png, depth_map.png and "
                    "midline_*.png not drawn (apt-get install gnuplot-nox)");
    return;
  }
  if (PlotDepthMap(out, located.depth)) plots.push_back(out + "/depth_map.png");
  const auto* midlines = std::get_if<PaperDiagnostics>(&located.center.diagnostics);
  if (!midlines) return;
  if (PlotMidlineFit(out, "midline_horizontal", frame_name + ": horizontal midline",
                     midlines->horizontal)) {
    plots.push_back(out + "/midline_horizontal.png");
  }
  if (PlotMidlineFit(out, "midline_vertical", frame_name + ": vertical midline",
                     midlines->vertical)) {
    plots.push_back(out + "/midline_vertical.png");
  }
}

// Fig. 5: the ground truth and each method's first ok center of the frame on the image.
void WriteCenterOverlays(const std::string& out, const std::vector<std::string>& methods,
                         const std::vector<FrameResult>& results, const GroundTruthRow& row,
                         const Dataset::Frame& frame, const cv::Rect2d& box,
                         std::vector<std::string>& plots) {
  std::vector<std::pair<std::string, cv::Point2d>> centers;
  double max_error_px = 0;
  for (const std::string& method : methods) {
    for (const FrameResult& r : results) {
      if (r.method != method || r.frame != row.frame) continue;
      if (r.ok) {
        centers.emplace_back(method, *r.center_px);
        max_error_px = std::max(max_error_px, cv::norm(*r.center_px - row.center_px));
      }
      break;
    }
  }
  DrawCenterOverlay(out + "/center_overlay_drogue.png", frame.left, box, 3, row.center_px, centers);
  plots.push_back(out + "/center_overlay_drogue.png");
  const int half = std::clamp(static_cast<int>(std::ceil(1.5 * max_error_px)), 6,
                              static_cast<int>(box.width / 2));
  const cv::Rect zoom(cvRound(row.center_px.x) - half, cvRound(row.center_px.y) - half,
                      2 * half + 1, 2 * half + 1);
  DrawCenterOverlay(out + "/center_overlay.png", frame.left, zoom,
                    std::max(1, 640 / zoom.width), row.center_px, centers);
  plots.push_back(out + "/center_overlay.png");
}

}  // namespace

std::vector<std::string> WriteExperimentFigures(const ExperimentOptions& options,
                                                const Dataset& dataset,
                                                const std::vector<FrameResult>& results,
                                                const std::vector<MethodDisplacement>& displacement,
                                                const cv::Point2d& rig_axis_mm,
                                                std::vector<std::string>& notes) {
  std::vector<std::string> plots;
  const std::string& out = options.out_dir;
  if (GnuplotAvailable() && PlotErrorVsDisplacement(out, displacement)) {
    plots.push_back(out + "/error_vs_displacement.png");
  }
  const std::vector<GroundTruthRow>& truth = dataset.ground_truth();
  if (truth.empty()) return plots;
  const GroundTruthRow row = *std::max_element(
      truth.begin(), truth.end(), [&](const GroundTruthRow& a, const GroundTruthRow& b) {
        return LateralDisplacementMm(a, rig_axis_mm) < LateralDisplacementMm(b, rig_axis_mm);
      });
  const Dataset::Frame frame = dataset.Load(row.frame);
  if (!frame.error.empty()) {
    notes.push_back("figures: " + frame.error);
    return plots;
  }
  const cv::Rect2d image(0, 0, dataset.rig().image_size.width, dataset.rig().image_size.height);
  const cv::Rect2d box = GroundTruthBox(dataset.rig(), row) & image;
  WriteLocateFigures(out, dataset, frame, box, plots, notes);
  WriteCenterOverlays(out, options.methods, results, row, frame, box, plots);
  return plots;
}

}  // namespace drogue
