#include "drogue/center/paper_center.h"

#include <algorithm>
#include <cmath>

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

// Stage-3 samples: matched points within `range_px` of the midline through `center`,
// (position along the midline from the ROI corner, depth), px.
std::vector<cv::Point2d> DenseMidlineSamples(const DepthMapResult& depth, Axis axis,
                                             cv::Point2d center_rectified_px, int range_px) {
  std::vector<cv::Point2d> samples;
  for (const StereoPoint& p : depth.points) {
    const cv::Point2d& q = p.left_rectified_px;
    if (axis == Axis::kHorizontal && std::abs(q.y - center_rectified_px.y) <= range_px) {
      samples.emplace_back(q.x - depth.origin_px.x, p.point_in_left_mm.z);
    } else if (axis == Axis::kVertical && std::abs(q.x - center_rectified_px.x) <= range_px) {
      samples.emplace_back(q.y - depth.origin_px.y, p.point_in_left_mm.z);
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

}  // namespace

void PaperCenterOptions::Check() const {
  CheckInput(band_cells >= 0, "paper: band_cells must be non-negative");
  CheckInput(edge_sigmas > 0, "paper: edge_sigmas must be positive");
  CheckInput(x_range_px >= 0 && y_range_px >= 0, "paper: x_range_px, y_range_px must be >= 0");
  CheckInput(edge_search_px >= 0, "paper: edge_search_px must be non-negative");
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
  const double g = depth.grid_factor;
  // Stage 2 on both midlines.
  cv::Point2d center_rect;
  for (Axis axis : {Axis::kHorizontal, Axis::kVertical}) {
    MidlineFit& line = axis == Axis::kHorizontal ? result.horizontal : result.vertical;
    const double origin = axis == Axis::kHorizontal ? depth.origin_px.x : depth.origin_px.y;
    line.grid_factor = g;
    line.profile_cells = DepthMapProfile(depth.depth_mm, axis, options_.band_cells);
    line.fit = FitDoubleGaussian(options_.fit, line.profile_cells);
    if (!line.fit.success) {
      result.message = std::string("paper: ") +
                       (axis == Axis::kHorizontal ? "horizontal" : "vertical") +
                       " midline: " + line.fit.message;
      return result;
    }
    line.edges_cells = RingEdgesFromFit(line.fit.model, options_.edge_sigmas);
    line.edges_px = {line.edges_cells.e1 * g, line.edges_cells.e2 * g, line.edges_cells.e3 * g,
                     line.edges_cells.e4 * g};
    const double center = WeightedCenter(options_.weighting, line.edges_cells, origin, g);
    line.center_px = center - origin;
    (axis == Axis::kHorizontal ? center_rect.x : center_rect.y) = center;
  }
  if (options_.stage3) {
    // Stage 3: dense midline points through the stage-2 center, image-gradient edges.
    const cv::Mat& image = input.roi.left;  // FindSubpixelEdges smooths the profile itself
    const cv::Point2d center_local = center_rect - cv::Point2d(depth.origin_px);
    cv::Point2d refined = center_rect;
    for (Axis axis : {Axis::kHorizontal, Axis::kVertical}) {
      const bool horizontal = axis == Axis::kHorizontal;
      MidlineFit& line = horizontal ? result.horizontal : result.vertical;
      const std::vector<cv::Point2d> dense = DenseMidlineSamples(
          depth, axis, center_rect, horizontal ? options_.x_range_px : options_.y_range_px);
      const double split = g * (line.fit.model.mean1 + line.fit.model.mean2) / 2;
      const std::optional<RingEdges> from_points = RingEdgesFromSamples(dense, split);
      if (!from_points || !Ordered(*from_points)) {
        result.message = std::string("paper: stage 3: too few points on the ") +
                         (horizontal ? "horizontal" : "vertical") + " midline";
        return result;
      }
      const LineProfile profile =
          horizontal ? SampleLine(image, {0, center_local.y}, {image.cols - 1.0, center_local.y}, 1)
                     : SampleLine(image, {center_local.x, 0}, {center_local.x, image.rows - 1.0}, 1);
      const RingEdges snapped = SnapToImageEdges(
          *from_points, FindSubpixelEdges(options_.image_edges, profile), options_.edge_search_px);
      line.edges_px = Ordered(snapped) ? snapped : *from_points;
      line.points_px = dense;
      const double origin = horizontal ? depth.origin_px.x : depth.origin_px.y;
      const double center = WeightedCenter(options_.weighting, line.edges_px, origin, 1.0);
      line.center_px = center - origin;
      (horizontal ? refined.x : refined.y) = center;
    }
    center_rect = refined;
  }
  if (!std::isfinite(center_rect.x) || !std::isfinite(center_rect.y)) {
    result.message = "paper: non-finite center";
    return result;
  }
  result.center_px = RectifiedToRaw(input.rig, input.rect, Camera::kLeft, {center_rect})[0];
  // Confidence: how well the stage-2 double Gaussians explain their profiles.
  double confidence = 1;
  for (const MidlineFit* line : {&result.horizontal, &result.vertical}) {
    const double peak = std::max(line->fit.model.amplitude1, line->fit.model.amplitude2);
    confidence = std::min(confidence, std::clamp(1 - line->fit.rms_residual / peak, 0.0, 1.0));
  }
  result.confidence = confidence;
  result.success = true;
  return result;
}

}  // namespace drogue
