#include "drogue/center/paper_center.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include <opencv2/imgproc.hpp>

#include "drogue/center/paper_eq2.h"
#include "drogue/util/error.h"

namespace drogue {
namespace {

enum class Axis { kHorizontal, kVertical };

// Stage-2 profile: the depth map averaged over a (2b+1)^2 box of cells, zeros included (an
// occupancy-weighted depth, which a sparse map needs: a single cell is mostly empty), read
// along the middle row or column.
std::vector<cv::Point2d> DepthMapProfile(const cv::Mat& depth_mm, Axis axis, int band_cells) {
  cv::Mat smooth;
  cv::boxFilter(depth_mm, smooth, CV_64F, cv::Size(2 * band_cells + 1, 2 * band_cells + 1),
                cv::Point(-1, -1), true, cv::BORDER_CONSTANT);
  const bool horizontal = axis == Axis::kHorizontal;
  const int length = horizontal ? smooth.cols : smooth.rows;
  const int middle = (horizontal ? smooth.rows : smooth.cols) / 2;
  std::vector<cv::Point2d> samples;
  for (int i = 0; i < length; ++i) {
    samples.emplace_back(i, horizontal ? smooth.at<double>(middle, i) : smooth.at<double>(i, middle));
  }
  return samples;
}

// Stage-3 samples: points within `range_px` of the midline through `center_px`, (position
// along the midline from `origin_px`, depth), px.
std::vector<cv::Point2d> DenseMidlineSamples(const std::vector<cv::Point3d>& points_px_mm,
                                             cv::Point origin_px, Axis axis,
                                             cv::Point2d center_px, int range_px) {
  std::vector<cv::Point2d> samples;
  for (const cv::Point3d& p : points_px_mm) {
    if (axis == Axis::kHorizontal && std::abs(p.y - center_px.y) <= range_px) {
      samples.emplace_back(p.x - origin_px.x, p.z);
    } else if (axis == Axis::kVertical && std::abs(p.x - center_px.x) <= range_px) {
      samples.emplace_back(p.y - origin_px.y, p.z);
    }
  }
  return samples;
}

// Moves each edge to the nearest gradient edge of the ROI image along the midline.
RingEdges SnapToImageEdges(const RingEdges& edges_px, const std::vector<SubpixelEdge>& image_edges,
                           double search_px) {
  RingEdges out = edges_px;
  for (double* e : {&out.e1, &out.e2, &out.e3, &out.e4}) {
    double best = search_px;
    double snapped = *e;
    for (const SubpixelEdge& edge : image_edges) {
      const double distance = std::abs(edge.position_px - *e);
      if (distance <= best) {
        best = distance;
        snapped = edge.position_px;
      }
    }
    *e = snapped;
  }
  return out;
}

bool Ordered(const RingEdges& e) { return e.e1 < e.e2 && e.e2 < e.e3 && e.e3 < e.e4; }

// One camera's side of the depth map: the map, the rectified pixel of its cell (0, 0)'s
// corner, the points at their rectified pixels in this camera with their depth (x, y px;
// Z mm), and the rectified ROI image with the rectified pixel of its (0, 0). The midlines
// span the left ROI's size from the map's corner.
struct View {
  const cv::Mat& depth_mm;
  cv::Point origin_px;
  std::vector<cv::Point3d> points_px_mm;
  const cv::Mat& image;
  cv::Point image_origin_px;
  cv::Size window_px;
};

// Stages 2 (and 3) on one view: the center in its rectified pixels, the midline fits in
// `horizontal` and `vertical`; nullopt with `message` when a stage fails.
std::optional<cv::Point2d> CenterOfView(const PaperCenterOptions& options, const View& view,
                                        int grid_factor, MidlineFit& horizontal,
                                        MidlineFit& vertical, std::string& message) {
  const double g = grid_factor;
  cv::Point2d center_rect;
  for (Axis axis : {Axis::kHorizontal, Axis::kVertical}) {
    MidlineFit& line = axis == Axis::kHorizontal ? horizontal : vertical;
    const double origin = axis == Axis::kHorizontal ? view.origin_px.x : view.origin_px.y;
    line.grid_factor = g;
    line.profile_cells = DepthMapProfile(view.depth_mm, axis, options.band_cells);
    line.fit = FitDoubleGaussian(options.fit, line.profile_cells);
    if (!line.fit.success) {
      message = std::string(axis == Axis::kHorizontal ? "horizontal" : "vertical") +
                " midline: " + line.fit.message;
      return std::nullopt;
    }
    line.edges_cells = RingEdgesFromFit(line.fit.model, options.edge_sigmas);
    line.edges_px = {line.edges_cells.e1 * g, line.edges_cells.e2 * g, line.edges_cells.e3 * g,
                     line.edges_cells.e4 * g};
    const double center = WeightedCenter(options.weighting, line.edges_cells, origin, g);
    line.center_px = center - origin;
    (axis == Axis::kHorizontal ? center_rect.x : center_rect.y) = center;
  }
  auto finite = [&](cv::Point2d center) -> std::optional<cv::Point2d> {
    if (std::isfinite(center.x) && std::isfinite(center.y)) return center;
    message = "non-finite center";
    return std::nullopt;
  };
  if (!options.stage3) return finite(center_rect);
  // Stage 3: dense midline points through the stage-2 center, image-gradient edges (the
  // midline sampled over the window, in the image's pixels; FindSubpixelEdges smooths it).
  const cv::Point2d center_in_image = center_rect - cv::Point2d(view.image_origin_px);
  const cv::Point2d corner_in_image = cv::Point2d(view.origin_px - view.image_origin_px);
  cv::Point2d refined = center_rect;
  for (Axis axis : {Axis::kHorizontal, Axis::kVertical}) {
    const bool is_horizontal = axis == Axis::kHorizontal;
    MidlineFit& line = is_horizontal ? horizontal : vertical;
    const std::vector<cv::Point2d> dense =
        DenseMidlineSamples(view.points_px_mm, view.origin_px, axis, center_rect,
                            is_horizontal ? options.x_range_px : options.y_range_px);
    const double split = g * (line.fit.model.mean1 + line.fit.model.mean2) / 2;
    const std::optional<RingEdges> from_points = RingEdgesFromSamples(dense, split);
    if (!from_points || !Ordered(*from_points)) {
      message = std::string("stage 3: too few points on the ") +
                (is_horizontal ? "horizontal" : "vertical") + " midline";
      return std::nullopt;
    }
    const LineProfile profile =
        is_horizontal
            ? SampleLine(view.image, {corner_in_image.x, center_in_image.y},
                         {corner_in_image.x + view.window_px.width - 1.0, center_in_image.y}, 1)
            : SampleLine(view.image, {center_in_image.x, corner_in_image.y},
                         {center_in_image.x, corner_in_image.y + view.window_px.height - 1.0}, 1);
    const RingEdges snapped = SnapToImageEdges(
        *from_points, FindSubpixelEdges(options.image_edges, profile), options.edge_search_px);
    line.edges_px = Ordered(snapped) ? snapped : *from_points;
    line.points_px = dense;
    const double origin = is_horizontal ? view.origin_px.x : view.origin_px.y;
    const double center = WeightedCenter(options.weighting, line.edges_px, origin, 1.0);
    line.center_px = center - origin;
    (is_horizontal ? refined.x : refined.y) = center;
  }
  return finite(refined);
}

}  // namespace

void PaperCenterOptions::Check() const {
  CheckInput(band_cells >= 0, "paper: band_cells must be non-negative");
  CheckInput(edge_sigmas > 0, "paper: edge_sigmas must be positive");
  CheckInput(x_range_px >= 0 && y_range_px >= 0, "paper: x_range_px, y_range_px must be >= 0");
  CheckInput(edge_search_px >= 0, "paper: edge_search_px must be non-negative");
  CheckInput(max_row_disagreement_px >= 0, "paper: max_row_disagreement_px must be non-negative");
  fit.Check();
  image_edges.Check();
}

double WeightedCenter(PaperCenterOptions::Weighting weighting, const RingEdges& edges,
                      double box_origin_px, double grid_factor) {
  switch (weighting) {
    case PaperCenterOptions::Weighting::kPrinted:
      return PaperEq2(edges, box_origin_px, grid_factor);
    case PaperCenterOptions::Weighting::kMirrored:
      return PaperEq2Mirrored(edges, box_origin_px, grid_factor);
    case PaperCenterOptions::Weighting::kMidpoint:
      return InnerMidpoint(edges, box_origin_px, grid_factor);
  }
  return 0;
}

PaperCenterEstimator::PaperCenterEstimator(const PaperCenterOptions& options) : options_(options) {
  options_.Check();
}

CenterResult PaperCenterEstimator::Estimate(const CenterInput& input) const {
  CenterResult result;
  const DepthMapResult& depth = input.depth;
  if (!depth.success) {
    result.message = "paper: no depth map: " + depth.message;
    return result;
  }
  std::vector<cv::Point3d> left_points, right_points;
  for (const StereoPoint& p : depth.points) {
    left_points.emplace_back(p.left_rectified_px.x, p.left_rectified_px.y, p.point_in_left_mm.z);
    right_points.emplace_back(p.right_rectified_px.x, p.right_rectified_px.y,
                              p.point_in_left_mm.z);
  }
  const cv::Size window = input.roi.left.size();
  const View left{depth.depth_mm,      depth.origin_px, std::move(left_points),
                  input.roi.left,      depth.origin_px, window};
  PaperDiagnostics& midlines = result.diagnostics.emplace<PaperDiagnostics>();
  const std::optional<cv::Point2d> left_center = CenterOfView(
      options_, left, depth.grid_factor, midlines.horizontal, midlines.vertical, result.message);
  if (!left_center) {
    result.message = "paper: " + result.message;
    return result;
  }
  result.center_px = RectifiedToRaw(input.rig, input.rect, Camera::kLeft, {*left_center})[0];
  result.success = true;
  // The 3D point: the same procedure on the right view, the two centers triangulated.
  const View right{depth.right_depth_mm,   depth.right_origin_px, std::move(right_points),
                   input.roi.right,        input.roi.right_roi_rect_px.tl(), window};
  MidlineFit right_horizontal, right_vertical;
  std::string right_message;
  const std::optional<cv::Point2d> right_center =
      CenterOfView(options_, right, depth.grid_factor, right_horizontal, right_vertical,
                   right_message);
  if (!right_center) {
    result.message = "paper: no 3D point: right image: " + right_message;
  } else if (std::abs(left_center->y - right_center->y) > options_.max_row_disagreement_px) {
    result.message = "paper: no 3D point: the left and right centers' rows disagree";
  } else if (!(left_center->x - right_center->x > 0)) {
    result.message = "paper: no 3D point: non-positive disparity";
  } else {
    result.center_in_left_mm = TriangulateRectified(
        input.rect, {left_center->x, 0.5 * (left_center->y + right_center->y)},
        left_center->x - right_center->x);
  }
  // Confidence: how well the stage-2 double Gaussians explain their profiles.
  double confidence = 1;
  for (const MidlineFit* line : {&midlines.horizontal, &midlines.vertical}) {
    const double peak = std::max(line->fit.model.amplitude1, line->fit.model.amplitude2);
    confidence = std::min(confidence, std::clamp(1 - line->fit.rms_residual / peak, 0.0, 1.0));
  }
  result.confidence = confidence;
  return result;
}

}  // namespace drogue
