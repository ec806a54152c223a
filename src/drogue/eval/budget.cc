#include "drogue/eval/budget.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "drogue/center/paper_center.h"
#include "drogue/eval/metrics.h"
#include "drogue/eval/plot.h"
#include "drogue/pipeline/locator.h"

namespace drogue {
namespace {

struct RmsSum {
  double sum_sq = 0;
  int count = 0;
  void Add(double error) {
    sum_sq += error * error;
    ++count;
  }
  std::optional<double> Rms() const {
    if (count == 0) return std::nullopt;
    return std::sqrt(sum_sq / count);
  }
};

struct MeanSum {
  double sum = 0;
  int count = 0;
  std::optional<double> Mean() const {
    if (count == 0) return std::nullopt;
    return sum / count;
  }
};

// The paper methods' midline of `axis` (their diagnostics, center/estimator.h).
const MidlineFit& Midline(const CenterResult& center, MidlineAxis axis) {
  const PaperDiagnostics& paper = std::get<PaperDiagnostics>(center.diagnostics);
  return axis == MidlineAxis::kHorizontal ? paper.horizontal : paper.vertical;
}

PaperCenterOptions::Weighting WeightingOf(const std::string& method) {
  if (method == "paper-mirrored") return PaperCenterOptions::Weighting::kMirrored;
  if (method == "paper-midpoint") return PaperCenterOptions::Weighting::kMidpoint;
  return PaperCenterOptions::Weighting::kPrinted;
}

bool IsPaperFamily(const std::string& method) {
  return method == "paper-eq2" || method == "paper" || method == "paper-mirrored" ||
         method == "paper-midpoint";
}

RingEdges ToRingEdges(const std::array<double, 4>& e) { return {e[0], e[1], e[2], e[3]}; }

// Adds the errors of `found` (px along the line) against `truth`: outer X1, X4, inner X2, X3.
void AddEdgeErrors(const RingEdges& found, const std::array<double, 4>& truth, RmsSum& outer,
                   RmsSum& inner) {
  outer.Add(found.e1 - truth[0]);
  inner.Add(found.e2 - truth[1]);
  inner.Add(found.e3 - truth[2]);
  outer.Add(found.e4 - truth[3]);
}

// Share of the true ring-cone cells of the depth map's middle row (column) whose band
// across the midline holds a point; nullopt without the truth on that line.
std::optional<double> WallCoverage(const DepthMapResult& depth, const Rectification& rect,
                                   const DrogueModel& model, const DroguePose& pose,
                                   MidlineAxis axis, int band_cells) {
  const bool horizontal = axis == MidlineAxis::kHorizontal;
  const cv::Mat& map = depth.depth_mm;
  const int g = depth.grid_factor;
  const int middle = horizontal ? map.rows / 2 : map.cols / 2;
  const int length = horizontal ? map.cols : map.rows;
  const cv::Point2d origin(depth.origin_px);
  const double cell_center = (g - 1) / 2.0;
  const double line = (horizontal ? origin.y : origin.x) + middle * g + cell_center;
  const auto truth = TrueRingEdgesPx(rect, model, pose, axis, line);
  if (!truth) return std::nullopt;
  int wall = 0, covered = 0;
  for (int i = 0; i < length; ++i) {
    const double along = (horizontal ? origin.x : origin.y) + i * g + cell_center;
    const bool on_wall = (along >= (*truth)[0] && along <= (*truth)[1]) ||
                         (along >= (*truth)[2] && along <= (*truth)[3]);
    if (!on_wall) continue;
    ++wall;
    for (int k = std::max(0, middle - band_cells);
         k <= std::min((horizontal ? map.rows : map.cols) - 1, middle + band_cells); ++k) {
      if ((horizontal ? map.at<double>(k, i) : map.at<double>(i, k)) != 0) {
        ++covered;
        break;
      }
    }
  }
  if (wall == 0) return std::nullopt;
  return static_cast<double>(covered) / wall;
}

std::string Cell(const std::optional<double>& value, const char* format = "%.2f") {
  if (!value) return "-";
  char text[32];
  std::snprintf(text, sizeof text, format, *value);
  return text;
}

std::string Pair(const AxisRms& rms, const char* format = "%.2f") {
  return Cell(rms.horizontal_px, format) + " / " + Cell(rms.vertical_px, format);
}

// One method's running sums over its frames.
struct BudgetSums {
  StageBudget b;
  std::vector<int> label_counts = std::vector<int>(kNumSurfaceLabels, 0);
  int points = 0, inliers = 0;
  MeanSum coverage[2];
  RmsSum s2_outer[2], s2_inner[2], s3_outer[2], s3_inner[2], eq2_true[2], found[2];
};

// What scoring a frame needs besides the frame: the method's locator and its settings.
struct BudgetContext {
  const Locator& locator;
  const StereoRig& rig;
  PaperCenterOptions::Weighting weighting;
  int band_cells = 0;
  bool stage3 = true;
};

// Matching: every kept point's surface and whether its disparity is an inlier.
void ScoreMatches(const BudgetContext& c, const DrogueModel& model, const DroguePose& pose,
                  const DepthMapResult& depth, BudgetSums& sums) {
  sums.b.matches_per_frame += depth.num_matches;
  for (const StereoPoint& p : depth.points) {
    const PixelTruth t =
        TruthAtRectifiedLeftPx(c.locator.rectification(), model, pose, p.left_rectified_px);
    ++sums.label_counts[static_cast<int>(t.label)];
    ++sums.points;
    sums.inliers += t.label != SurfaceLabel::kBackground &&
                    std::abs(p.disparity_px - t.disparity_px) <= kInlierDisparityPx;
  }
}

// The formula's own error (eq. 2 on the true edges through the true center) and the error of
// the center found.
void ScoreCenters(const BudgetContext& c, const DrogueModel& model, const DroguePose& pose,
                  const GroundTruthRow& truth, const LocateResult& located, BudgetSums& sums) {
  const Rectification& rect = c.locator.rectification();
  const cv::Point2d center_true = TrueCenterRectifiedPx(rect, model, pose);
  const auto true_h = TrueRingEdgesPx(rect, model, pose, MidlineAxis::kHorizontal, center_true.y);
  const auto true_v = TrueRingEdgesPx(rect, model, pose, MidlineAxis::kVertical, center_true.x);
  if (true_h && true_v) {
    const cv::Point2d eq2_rect(WeightedCenter(c.weighting, ToRingEdges(*true_h), 0, 1),
                               WeightedCenter(c.weighting, ToRingEdges(*true_v), 0, 1));
    const cv::Point2d error =
        RectifiedToRaw(c.rig, rect, Camera::kLeft, {eq2_rect})[0] - truth.center_px;
    sums.eq2_true[0].Add(error.x);
    sums.eq2_true[1].Add(error.y);
  }
  if (located.success) {
    const cv::Point2d error = located.center.center_px - truth.center_px;
    sums.found[0].Add(error.x);
    sums.found[1].Add(error.y);
  } else {
    ++sums.b.lost;
  }
}

// Wall coverage and the ring edges of stage 2 (the depth map's middle row and column) and
// stage 3 (the ROI's midlines) against the truth on the same lines.
void ScoreEdges(const BudgetContext& c, const DrogueModel& model, const DroguePose& pose,
                const LocateResult& located, BudgetSums& sums) {
  const Rectification& rect = c.locator.rectification();
  const DepthMapResult& depth = located.depth;
  const cv::Point2d origin(depth.origin_px);
  const double g = depth.grid_factor;
  const double cell_center = (g - 1) / 2.0;
  bool stage2_ok = true;
  for (int a = 0; a < 2; ++a) {
    const MidlineAxis axis = a == 0 ? MidlineAxis::kHorizontal : MidlineAxis::kVertical;
    if (const auto coverage = WallCoverage(depth, rect, model, pose, axis, c.band_cells)) {
      sums.coverage[a].sum += *coverage;
      ++sums.coverage[a].count;
    }
    const MidlineFit& line = Midline(located.center, axis);
    if (!line.fit.success) {
      stage2_ok = false;
      continue;
    }
    const double o = a == 0 ? origin.x : origin.y;
    const int middle = a == 0 ? depth.depth_mm.rows / 2 : depth.depth_mm.cols / 2;
    const auto t = TrueRingEdgesPx(rect, model, pose, axis,
                                   (a == 0 ? origin.y : origin.x) + middle * g + cell_center);
    if (!t) continue;
    const RingEdges& e = line.edges_cells;
    AddEdgeErrors({o + e.e1 * g, o + e.e2 * g, o + e.e3 * g, o + e.e4 * g}, *t,
                  sums.s2_outer[a], sums.s2_inner[a]);
  }
  if (stage2_ok) ++sums.b.stage2_frames;
  if (!c.stage3 || !located.success) return;
  ++sums.b.stage3_frames;
  const cv::Size window = located.roi.left.size();
  const cv::Point2d roi_middle = origin + 0.5 * cv::Point2d(window.width - 1, window.height - 1);
  for (int a = 0; a < 2; ++a) {
    const MidlineAxis axis = a == 0 ? MidlineAxis::kHorizontal : MidlineAxis::kVertical;
    const auto t =
        TrueRingEdgesPx(rect, model, pose, axis, a == 0 ? roi_middle.y : roi_middle.x);
    if (!t) continue;
    const double o = a == 0 ? origin.x : origin.y;
    const RingEdges& e = Midline(located.center, axis).edges_px;
    AddEdgeErrors({o + e.e1, o + e.e2, o + e.e3, o + e.e4}, *t, sums.s3_outer[a],
                  sums.s3_inner[a]);
  }
}

// The budget from its sums: means per frame, shares, RMS.
StageBudget Finish(BudgetSums& sums) {
  StageBudget b = sums.b;
  if (b.frames > 0) {
    b.matches_per_frame /= b.frames;
    b.points_per_frame = static_cast<double>(sums.points) / b.frames;
  }
  if (sums.points > 0) {
    b.inlier_rate = static_cast<double>(sums.inliers) / sums.points;
    for (int l = 0; l < kNumSurfaceLabels; ++l) {
      b.label_share[l] = static_cast<double>(sums.label_counts[l]) / sums.points;
    }
  }
  b.wall_coverage = {sums.coverage[0].Mean(), sums.coverage[1].Mean()};
  b.stage2_outer = {sums.s2_outer[0].Rms(), sums.s2_outer[1].Rms()};
  b.stage2_inner = {sums.s2_inner[0].Rms(), sums.s2_inner[1].Rms()};
  b.stage3_outer = {sums.s3_outer[0].Rms(), sums.s3_outer[1].Rms()};
  b.stage3_inner = {sums.s3_inner[0].Rms(), sums.s3_inner[1].Rms()};
  b.eq2_true_edges = {sums.eq2_true[0].Rms(), sums.eq2_true[1].Rms()};
  b.found = {sums.found[0].Rms(), sums.found[1].Rms()};
  return b;
}

}  // namespace

std::vector<StageBudget> ComputeStageBudget(const Scenario& scenario, const Dataset& dataset,
                                            const std::vector<FrameResult>& results,
                                            const std::vector<std::string>& methods) {
  std::map<int, GroundTruthRow> truth_by_frame;
  for (const GroundTruthRow& row : dataset.ground_truth()) truth_by_frame[row.frame] = row;
  std::vector<StageBudget> budget;
  for (const std::string& method : methods) {
    if (!IsPaperFamily(method)) continue;
    LocateOptions locate;
    locate.method = method;
    locate.compensate = false;
    const Locator locator(locate, dataset.rig());
    const BudgetContext context{locator, dataset.rig(), WeightingOf(method),
                                locate.center.paper.band_cells, method != "paper-eq2"};
    BudgetSums sums;
    sums.b.method = method;
    std::set<int> seen;
    for (const FrameResult& r : results) {
      if (r.method != method || !r.box_px || !seen.insert(r.frame).second) continue;
      const auto truth = truth_by_frame.find(r.frame);
      if (truth == truth_by_frame.end() || r.frame >= static_cast<int>(scenario.frames.size())) {
        continue;
      }
      const Dataset::Frame frame = dataset.Load(r.frame);
      if (!frame.error.empty()) continue;
      const DroguePose& pose = scenario.frames[r.frame].pose;
      const LocateResult located = locator.Locate(frame.left, frame.right, *r.box_px);
      ++sums.b.frames;
      ScoreMatches(context, scenario.model, pose, located.depth, sums);
      ScoreCenters(context, scenario.model, pose, truth->second, located, sums);
      if (located.depth.success) ScoreEdges(context, scenario.model, pose, located, sums);
    }
    budget.push_back(Finish(sums));
  }
  return budget;
}

std::string FormatStageBudgetTable(const std::vector<StageBudget>& budget) {
  if (budget.empty()) return "";
  std::vector<std::vector<std::string>> matching = {
      {"method", "frames", "matches", "kept", "inliers"}};
  for (int l = 0; l < kNumSurfaceLabels; ++l) {
    matching[0].push_back(SurfaceLabelName(static_cast<SurfaceLabel>(l)));
  }
  matching[0].push_back("wall coverage h / v");
  std::vector<std::vector<std::string>> edges = {
      {"method", "s2 frames", "s2 outer h / v", "s2 inner h / v", "s3 frames", "s3 outer h / v",
       "s3 inner h / v", "eq2 true edges u / v", "found u / v", "lost"}};
  for (const StageBudget& b : budget) {
    std::vector<std::string> row = {b.method, std::to_string(b.frames),
                                    Cell(b.matches_per_frame, "%.0f"),
                                    Cell(b.points_per_frame, "%.0f"),
                                    Cell(b.inlier_rate ? std::optional<double>(100 * *b.inlier_rate)
                                                       : std::nullopt,
                                         "%.0f%%")};
    for (double share : b.label_share) row.push_back(Cell(100 * share, "%.0f%%"));
    row.push_back(Pair(b.wall_coverage));
    matching.push_back(row);
    edges.push_back({b.method, std::to_string(b.stage2_frames), Pair(b.stage2_outer),
                     Pair(b.stage2_inner), std::to_string(b.stage3_frames), Pair(b.stage3_outer),
                     Pair(b.stage3_inner), Pair(b.eq2_true_edges), Pair(b.found),
                     std::to_string(b.lost)});
  }

  return "Stage budget, matching and depth map (matches and kept points per frame; inliers: "
         "disparity within 0.5 px of the truth; share of kept points per surface; wall "
         "coverage of the midline bands)\n" +
         FormatRows(matching) +
         "Stage budget, ring edges and eq. 2 (RMS px: edges against the truth on the same "
         "line, s2 = stage 2, s3 = stage 3; eq. 2 on the true edges through the true center; "
         "the center found)\n" +
         FormatRows(edges);
}

std::vector<std::string> PlotMidlinesAgainstTruth(const Scenario& scenario, const Dataset& dataset,
                                                  const FrameResult& result,
                                                  const std::string& dir) {
  std::vector<std::string> written;
  if (!IsPaperFamily(result.method) || !result.box_px || !GnuplotAvailable() ||
      result.frame >= static_cast<int>(scenario.frames.size())) {
    return written;
  }
  const Dataset::Frame frame = dataset.Load(result.frame);
  if (!frame.error.empty()) return written;
  LocateOptions locate;
  locate.method = result.method;
  locate.compensate = false;
  const Locator locator(locate, dataset.rig());
  const LocateResult located = locator.Locate(frame.left, frame.right, *result.box_px);
  const DepthMapResult& depth = located.depth;
  if (!depth.success) return written;
  const Rectification& rect = locator.rectification();
  const DroguePose& pose = scenario.frames[result.frame].pose;
  const cv::Point2d origin(depth.origin_px);
  const double g = depth.grid_factor, cell_center = (g - 1) / 2.0;
  const cv::Size window = located.roi.left.size();
  auto num = [](double x) { return std::to_string(x); };
  for (int a = 0; a < 2; ++a) {
    const MidlineAxis axis = a == 0 ? MidlineAxis::kHorizontal : MidlineAxis::kVertical;
    const MidlineFit& line = Midline(located.center, axis);
    const double o = a == 0 ? origin.x : origin.y;
    const int middle = a == 0 ? depth.depth_mm.rows / 2 : depth.depth_mm.cols / 2;
    const double stage2_line = (a == 0 ? origin.y : origin.x) + middle * g + cell_center;
    const double stage3_line = (a == 0 ? origin.y : origin.x) +
                               0.5 * ((a == 0 ? window.height : window.width) - 1);
    std::string data;
    for (const cv::Point2d& p : line.profile_cells) data += num(o + p.x * g) + " " + num(p.y) + "\n";
    std::string script = "set title 'frame " + std::to_string(result.frame) + ", " +
                         result.method + ": " + (a == 0 ? "horizontal" : "vertical") +
                         " midline'\nset xlabel 'rectified left px along the midline'\n"
                         "set ylabel 'ring-cone depth, mm (0: no point)'\nset grid\n"
                         "set samples 1000\n";
    auto arrows = [&](const std::array<double, 4>& edges, const std::string& style) {
      for (double e : edges) {
        script += "set arrow from " + num(e) + ", graph 0 to " + num(e) + ", graph 1 nohead " +
                  style + "\n";
      }
    };
    std::string plot = "plot '" + std::string("fig4_") + std::to_string(result.frame) + "_" +
                       result.method + (a == 0 ? "_horizontal" : "_vertical") +
                       ".dat' using 1:2 with points pt 7 ps 0.6 title 'stage-2 profile'";
    if (line.fit.success) {
      const DoubleGaussian& m = line.fit.model;
      script += "u(x) = (x - (" + num(o) + ")) / " + num(g) + "\nf(x) = " + num(m.offset) +
                " + " + num(m.amplitude1) + "*exp(-(u(x)-(" + num(m.mean1) + "))**2/(2*" +
                num(m.sigma1) + "**2)) + " + num(m.amplitude2) + "*exp(-(u(x)-(" +
                num(m.mean2) + "))**2/(2*" + num(m.sigma2) + "**2))\n";
      const RingEdges& e = line.edges_cells;
      arrows({o + e.e1 * g, o + e.e2 * g, o + e.e3 * g, o + e.e4 * g}, "lc rgb 'red' dt 2");
      plot += ", f(x) with lines lw 2 title 'double Gaussian', NaN with lines lc rgb 'red' dt 2 "
              "title 'stage-2 edges'";
    }
    if (located.success && result.method != "paper-eq2") {
      const RingEdges& e = line.edges_px;
      arrows({o + e.e1, o + e.e2, o + e.e3, o + e.e4}, "lc rgb 'blue' lw 2");
      plot += ", NaN with lines lc rgb 'blue' lw 2 title 'stage-3 edges'";
    }
    if (const auto t = TrueRingEdgesPx(rect, scenario.model, pose, axis, stage2_line)) {
      arrows(*t, "lc rgb 'dark-green' dt 3");
      plot += ", NaN with lines lc rgb 'dark-green' dt 3 title 'true edges (stage-2 line)'";
    }
    if (const auto t = TrueRingEdgesPx(rect, scenario.model, pose, axis, stage3_line)) {
      arrows(*t, "lc rgb 'dark-green' lw 2");
      plot += ", NaN with lines lc rgb 'dark-green' lw 2 title 'true edges (stage-3 line)'";
    }
    const std::string name = "fig4_" + std::to_string(result.frame) + "_" + result.method +
                             (a == 0 ? "_horizontal" : "_vertical");
    if (RunGnuplot(dir, name, data, script + plot + "\n")) written.push_back(dir + "/" + name + ".png");
  }
  return written;
}

}  // namespace drogue
