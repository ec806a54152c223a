#include "drogue/center/paper_center.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include <opencv2/imgproc.hpp>

#include "drogue/center/paper_eq2.h"
#include "drogue/util/error.h"

namespace drogue {
namespace {

enum class Axis { kHorizontal, kVertical };

// Section 2.1's segmentation on depth: "the depth values of the useless regions other than
// the ring cone are all set to zero". The drogue's front (rim plane) and back (coupling face)
// depths are robust extremes of the points' depths; a point is on the ring cone when it lies
// more than t = ring_depth_margin * (back - front) behind the front and before the back.
// A drogue shallower than min_ring_depth_span_mm has no such layers: every point counts.
enum class Layer { kFront, kRing, kBack };

struct RingDepth {
  double front_mm = 0, back_mm = 0, t_mm = 0;
  bool layered = false;
  Layer Of(double z_mm) const {
    if (!layered) return Layer::kRing;
    if (z_mm <= front_mm + t_mm) return Layer::kFront;
    return z_mm >= back_mm - t_mm ? Layer::kBack : Layer::kRing;
  }
};

RingDepth FindRingDepth(const PaperCenterOptions& options, const std::vector<cv::Point3d>& points) {
  RingDepth ring;
  if (points.empty()) return ring;
  std::vector<double> z;
  for (const cv::Point3d& p : points) z.push_back(p.z);
  auto quantile = [&](double q) {
    auto it = z.begin() + static_cast<std::ptrdiff_t>(q * (z.size() - 1));
    std::nth_element(z.begin(), it, z.end());
    return *it;
  };
  ring.front_mm = quantile(options.depth_quantile);
  ring.layered = quantile(1 - options.depth_quantile) - ring.front_mm >= options.min_ring_depth_span_mm;
  ring.back_mm = ring.front_mm + options.drogue_depth_mm;
  ring.t_mm = options.ring_depth_margin * options.drogue_depth_mm;
  return ring;
}

// Stage-2 profile: the ring cone's points rasterized into the depth map's cells, averaged
// over a (2b+1)^2 box of cells, zeros included (an occupancy-weighted depth, which a sparse
// map needs: a single cell is mostly empty), read along the middle row or column.
std::vector<cv::Point2d> DepthMapProfile(const std::vector<cv::Point3d>& points_px_mm,
                                         const RingDepth& ring, cv::Point origin_px,
                                         cv::Size map_size, int grid_factor, Axis axis,
                                         int band_cells) {
  cv::Mat ring_map(map_size, CV_64FC1, cv::Scalar(0));
  for (const cv::Point3d& p : points_px_mm) {
    if (ring.Of(p.z) != Layer::kRing) continue;
    const int j = static_cast<int>(std::floor((p.x - origin_px.x) / grid_factor));
    const int i = static_cast<int>(std::floor((p.y - origin_px.y) / grid_factor));
    if (i >= 0 && j >= 0 && i < ring_map.rows && j < ring_map.cols) ring_map.at<double>(i, j) = p.z;
  }
  cv::Mat smooth;
  cv::boxFilter(ring_map, smooth, CV_64F, cv::Size(2 * band_cells + 1, 2 * band_cells + 1),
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

// The image edge of the interval [low, high] nearest to `toward` (low or high), among those
// at least half as strong as the strongest one within `near_px` of `toward` (or, with none
// there, of the interval); the interval's middle without one.
double EdgeInInterval(const std::vector<SubpixelEdge>& image_edges, double low, double high,
                      double toward, double near_px) {
  auto pick = [&](double reach) -> std::optional<double> {
    double strongest = 0;
    for (const SubpixelEdge& e : image_edges) {
      if (e.position_px >= low && e.position_px <= high &&
          std::abs(e.position_px - toward) <= reach) {
        strongest = std::max(strongest, e.strength);
      }
    }
    if (strongest == 0) return std::nullopt;
    std::optional<double> best;
    for (const SubpixelEdge& e : image_edges) {
      if (e.position_px < low || e.position_px > high || e.strength < 0.5 * strongest ||
          std::abs(e.position_px - toward) > reach) {
        continue;
      }
      if (!best || std::abs(e.position_px - toward) < std::abs(*best - toward)) best = e.position_px;
    }
    return best;
  };
  if (const auto near = pick(near_px)) return *near;
  if (const auto any = pick(std::numeric_limits<double>::infinity())) return *any;
  return 0.5 * (low + high);
}

// Stage 3's edges on one midline, from its points' layers. The back layer (the coupling
// face) lies between X2 and X3, the front layer (the rim plane) outside X1 and X4, the ring
// cone between. `split` is the middle of the ring and `back_reach_px` how far the face
// reaches from it (0: no face seen, a flat target). On each side, the face's reach b and the
// innermost front point f bound the ring, and its own points (if any) split that span: the
// outer edge is the image edge between the outermost ring point (b without one) and f,
// nearest f (the outermost ring point without f, which is then that point + search_px); the
// inner edge the image edge between the face's farthest point on this line (b without one)
// and the innermost ring point (f without one), nearest b (the innermost ring point without
// a face). nullopt when a side has neither front nor ring points.
std::optional<RingEdges> Stage3Edges(const std::vector<cv::Point2d>& samples,
                                     const std::vector<cv::Point2d>& wide_samples,
                                     const RingDepth& ring, double split, double back_reach_px,
                                     const std::vector<SubpixelEdge>& image_edges,
                                     double search_px) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // Per side (0 runs outward to lower positions, 1 to higher), distances from split. The face
  // seen on this very line may reach less far than over the wider band when the line is off
  // the center.
  double back_here[2] = {back_reach_px, back_reach_px}, front[2] = {kInf, kInf},
         ring_in[2] = {kInf, kInf}, ring_out[2] = {-kInf, -kInf};
  double back_on_line[2] = {-kInf, -kInf};
  for (const cv::Point2d& s : samples) {
    if (ring.Of(s.y) != Layer::kBack) continue;
    const int side = s.x < split ? 0 : 1;
    back_on_line[side] = std::max(back_on_line[side], std::abs(s.x - split));
  }
  // The front layer over the wider band: the rim's image is large, so its chord changes
  // little across the band.
  for (const cv::Point2d& s : wide_samples) {
    const int side = s.x < split ? 0 : 1;
    const double d = std::abs(s.x - split);
    if (ring.Of(s.y) == Layer::kFront && d > back_reach_px) front[side] = std::min(front[side], d);
  }
  for (const cv::Point2d& s : samples) {
    const int side = s.x < split ? 0 : 1;
    const double d = std::abs(s.x - split);
    if (ring.Of(s.y) != Layer::kRing || d <= back_reach_px || d >= front[side]) continue;
    ring_in[side] = std::min(ring_in[side], d);
    ring_out[side] = std::max(ring_out[side], d);
  }
  double outer[2], inner[2];
  for (int side = 0; side < 2; ++side) {
    const bool has_ring = ring_in[side] != kInf, has_front = front[side] != kInf;
    if (!has_ring && !has_front) return std::nullopt;
    if (back_on_line[side] != -kInf) back_here[side] = std::min(back_reach_px, back_on_line[side]);
    const double f = has_front ? front[side] : ring_out[side] + search_px;
    const double sign = side == 0 ? -1 : 1;
    auto at = [&](double d) { return split + sign * d; };
    auto edge = [&](double d_from, double d_to, double d_toward) {
      return EdgeInInterval(image_edges, std::min(at(d_from), at(d_to)),
                            std::max(at(d_from), at(d_to)), at(d_toward), 2 * search_px);
    };
    outer[side] = edge(has_ring ? ring_out[side] : back_reach_px, f,
                       has_front ? f : ring_out[side]);
    inner[side] = edge(back_here[side], has_ring ? ring_in[side] : f,
                       back_reach_px > 0 || !has_ring ? back_reach_px : ring_in[side]);
  }
  return RingEdges{outer[0], inner[0], inner[1], outer[1]};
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
  const RingDepth ring = FindRingDepth(options, view.points_px_mm);
  cv::Point2d center_rect;
  for (Axis axis : {Axis::kHorizontal, Axis::kVertical}) {
    MidlineFit& line = axis == Axis::kHorizontal ? horizontal : vertical;
    const double origin = axis == Axis::kHorizontal ? view.origin_px.x : view.origin_px.y;
    line.grid_factor = g;
    line.profile_cells = DepthMapProfile(view.points_px_mm, ring, view.origin_px,
                                         view.depth_mm.size(), grid_factor, axis,
                                         options.band_cells);
    line.fit = FitDoubleGaussian(options.fit, line.profile_cells);
    if (!line.fit.success) {
      message = std::string(axis == Axis::kHorizontal ? "horizontal" : "vertical") +
                " midline: " + line.fit.message;
      if (!options.stage3) return std::nullopt;
      continue;  // stage 3 does not start from stage 2's result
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
  // Stage 3: the points near the ROI's midlines, image-gradient edges (the midline sampled
  // over the window, in the image's pixels; FindSubpixelEdges smooths it).
  const cv::Point2d roi_middle =
      cv::Point2d(view.origin_px) + 0.5 * cv::Point2d(view.window_px.width - 1, view.window_px.height - 1);
  const cv::Point2d center_in_image = roi_middle - cv::Point2d(view.image_origin_px);
  const cv::Point2d corner_in_image = cv::Point2d(view.origin_px - view.image_origin_px);
  cv::Point2d refined;
  for (Axis axis : {Axis::kHorizontal, Axis::kVertical}) {
    const bool is_horizontal = axis == Axis::kHorizontal;
    MidlineFit& line = is_horizontal ? horizontal : vertical;
    const std::vector<cv::Point2d> dense =
        DenseMidlineSamples(view.points_px_mm, view.origin_px, axis, roi_middle,
                            grid_factor * (is_horizontal ? options.x_range_cells : options.y_range_cells));
    // The coupling face's extent along the midline: its points (within a quarter of t of its
    // depth) over the wider band; the face's image reaches farthest on the row (column)
    // through its center, which lies in the band.
    double back_low = std::numeric_limits<double>::infinity(), back_high = -back_low;
    const std::vector<cv::Point2d> wide = DenseMidlineSamples(
        view.points_px_mm, view.origin_px, axis, roi_middle, grid_factor * options.y_range_cells);
    for (const cv::Point2d& p : wide) {
      if (!ring.layered || std::abs(p.y - ring.back_mm) > 0.25 * ring.t_mm) continue;
      back_low = std::min(back_low, p.x);
      back_high = std::max(back_high, p.x);
    }
    const LineProfile profile =
        is_horizontal
            ? SampleLine(view.image, {corner_in_image.x, center_in_image.y},
                         {corner_in_image.x + view.window_px.width - 1.0, center_in_image.y}, 1)
            : SampleLine(view.image, {center_in_image.x, corner_in_image.y},
                         {center_in_image.x, corner_in_image.y + view.window_px.height - 1.0}, 1);
    // The middle of the ring: of the face's extent, or, without a face (a flat target), of
    // stage 2's two peaks.
    std::optional<double> split;
    double back_reach = 0;
    if (back_low <= back_high) {
      split = 0.5 * (back_low + back_high);
      back_reach = 0.5 * (back_high - back_low);
    } else if (line.fit.success) {
      split = g * (line.fit.model.mean1 + line.fit.model.mean2) / 2;
    }
    const std::optional<RingEdges> edges =
        split ? Stage3Edges(dense, wide, ring, *split, back_reach,
                            FindSubpixelEdges(options.image_edges, profile), options.edge_search_px)
              : std::nullopt;
    if (!edges || !Ordered(*edges)) {
      message = std::string("stage 3: too few points on the ") +
                (is_horizontal ? "horizontal" : "vertical") + " midline";
      return std::nullopt;
    }
    line.edges_px = *edges;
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
  CheckInput(x_range_cells >= 0 && y_range_cells >= 0,
             "paper: x_range_cells, y_range_cells must be >= 0");
  CheckInput(edge_search_px >= 0, "paper: edge_search_px must be non-negative");
  CheckInput(depth_quantile >= 0 && depth_quantile < 0.5,
             "paper: depth_quantile must be in [0, 0.5)");
  CheckInput(ring_depth_margin >= 0 && ring_depth_margin < 0.5,
             "paper: ring_depth_margin must be in [0, 0.5)");
  CheckInput(min_ring_depth_span_mm >= 0, "paper: min_ring_depth_span_mm must be >= 0");
  CheckInput(drogue_depth_mm > 0, "paper: drogue_depth_mm must be positive");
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
