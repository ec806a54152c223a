#include "drogue/center/paper_center.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include <opencv2/imgproc.hpp>

#include "drogue/center/paper_eq2.h"
#include "drogue/match/row_zncc.h"
#include "drogue/util/error.h"
#include "drogue/util/statistics.h"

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
std::vector<cv::Point2d> BandSamples(const std::vector<cv::Point3d>& points_px_mm,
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

// disparity = intercept_px + slope * position_px: a straight line of disparity along a
// midline. The image of a 3D line, and a plane's section along an image line, have a
// disparity that is affine in the image position: so have the rim plane, the coupling face
// and the cone's generator on a midline through the axis.
struct DisparityLine {
  double intercept_px = 0, slope = 0;
  double At(double position_px) const { return intercept_px + slope * position_px; }
};

// The least-squares line through (position px, disparity px) samples, refitted twice on the
// samples within max(3 robust sigmas, floor_px) of the last fit (stray matches of another
// surface); a constant (slope 0) when the samples span less than min_span_px. nullopt with
// fewer than min_points.
std::optional<DisparityLine> FitDisparityLine(std::vector<cv::Point2d> samples,
                                              std::size_t min_points, double min_span_px,
                                              double floor_px) {
  DisparityLine line;
  min_points = std::max<std::size_t>(min_points, 1);
  for (int pass = 0; pass < 3; ++pass) {
    if (samples.size() < min_points) return std::nullopt;
    double low = samples[0].x, high = low, mx = 0, my = 0;
    for (const cv::Point2d& s : samples) {
      low = std::min(low, s.x);
      high = std::max(high, s.x);
      mx += s.x;
      my += s.y;
    }
    mx /= samples.size();
    my /= samples.size();
    double sxx = 0, sxy = 0;
    for (const cv::Point2d& s : samples) {
      sxx += (s.x - mx) * (s.x - mx);
      sxy += (s.x - mx) * (s.y - my);
    }
    line.slope = high - low >= min_span_px ? sxy / sxx : 0;
    line.intercept_px = my - line.slope * mx;
    std::vector<double> residuals;
    for (const cv::Point2d& s : samples) residuals.push_back(std::abs(s.y - line.At(s.x)));
    const double limit = std::max(3 * 1.4826 * Percentile(residuals, 50), floor_px);
    std::vector<cv::Point2d> kept;
    for (std::size_t k = 0; k < samples.size(); ++k) {
      if (residuals[k] <= limit) kept.push_back(samples[k]);
    }
    if (kept.size() == samples.size()) break;
    samples = std::move(kept);
  }
  return line;
}

// Where two lines cross, px; nullopt when they are (nearly) parallel.
std::optional<double> Crossing(const DisparityLine& a, const DisparityLine& b) {
  const double dslope = a.slope - b.slope;
  if (std::abs(dslope) < 1e-9) return std::nullopt;
  return (b.intercept_px - a.intercept_px) / dslope;
}

// One side of the ring cone's disparity profile along a midline: the face's line up to the
// inner junction, the rim plane's beyond the outer one, and the straight segment joining
// their values at the junctions between (`outward` = +1 when the outside lies at higher
// positions). Its cost on the samples: the squared residuals, each capped at cap_px^2 (a
// stray match costs the same wherever the junctions are).
double SideProfileCost(const std::vector<cv::Point2d>& samples, const DisparityLine& face,
                       const DisparityLine& rim, double outward, double inner_px,
                       double outer_px, double cap_px) {
  const double inner_value = face.At(inner_px), outer_value = rim.At(outer_px);
  double cost = 0;
  for (const cv::Point2d& s : samples) {
    const double t = outward * (s.x - inner_px), length = outward * (outer_px - inner_px);
    const double model = t <= 0        ? face.At(s.x)
                         : t >= length ? rim.At(s.x)
                                       : inner_value + (outer_value - inner_value) * t / length;
    cost += std::min((s.y - model) * (s.y - model), cap_px * cap_px);
  }
  return cost;
}

// Stage 3's edges on one midline, from (position px, disparity px) samples. Section 2.3's
// region fitting: the ring cone's depth gradient along a midline is regular ("the derivative
// of the absolute value of the gradient is a fixed value"), so on each side of `split` (the
// middle of the ring) a straight line is fitted to the ring cone's points of the midline's
// band (`narrow`; the wider band `wide` when the narrow one has too few) that lie inside the
// median of that side's front-layer points (the background lies beyond the rim), and one
// line each to the front layer (the rim plane) and the back layer (the coupling face; the
// depth back_mm without any) of the wide band. Where the wall's line meets the face's and
// the rim plane's are the first inner and outer junctions ("the Gaussian peak and valley
// junction point"); both are then refined together, sub-pixel, to the least capped-squares
// side profile (SideProfileCost) on that side's points of the wide band, over +-refine_px.
// nullopt when a side's wall has too few points or does not rise towards the rim.
std::optional<RingEdges> Stage3Edges(const PaperCenterOptions& options,
                                     const std::vector<cv::Point2d>& narrow,
                                     const std::vector<cv::Point2d>& wide, const RingDepth& ring,
                                     double split, const Rectification& rect) {
  const std::size_t min_points = options.min_wall_points;
  const double span = options.min_wall_span_px, floor_px = options.disparity_noise_px;
  auto disparity = [&](cv::Point2d s) { return cv::Point2d(s.x, rect.DisparityAtDepth(s.y)); };
  std::vector<cv::Point2d> front[2], back, wall[2][2], all[2];  // wall[band][side], band 0 narrow
  for (int band = 0; band < 2; ++band) {
    for (const cv::Point2d& s : band == 0 ? narrow : wide) {
      const Layer layer = ring.Of(s.y);
      const int side = s.x < split ? 0 : 1;
      if (layer == Layer::kRing) wall[band][side].push_back(disparity(s));
      if (band == 0) continue;
      all[side].push_back(disparity(s));
      if (layer == Layer::kFront) front[side].push_back(disparity(s));
      if (layer == Layer::kBack) back.push_back(disparity(s));
    }
  }
  std::vector<cv::Point2d> front_both = front[0];
  front_both.insert(front_both.end(), front[1].begin(), front[1].end());
  const DisparityLine face = FitDisparityLine(back, 1, span, floor_px)
                                 .value_or(DisparityLine{rect.DisparityAtDepth(ring.back_mm), 0});
  const std::optional<DisparityLine> rim = FitDisparityLine(front_both, 1, span, floor_px);
  if (!rim) return std::nullopt;
  double outer[2], inner[2];
  for (int side = 0; side < 2; ++side) {
    const double outward = side == 0 ? -1 : 1;
    std::vector<double> front_reach;
    for (const cv::Point2d& s : front[side]) front_reach.push_back(outward * (s.x - split));
    const double bound = front_reach.empty() ? std::numeric_limits<double>::infinity()
                                             : Percentile(front_reach, 50);
    std::vector<cv::Point2d> points;
    for (const cv::Point2d& s : wall[wall[0][side].size() >= min_points ? 0 : 1][side]) {
      if (outward * (s.x - split) < bound) points.push_back(s);
    }
    const std::optional<DisparityLine> line = FitDisparityLine(points, min_points, span, floor_px);
    // Disparity rises outwards (the rim is nearer than the face).
    if (!line || line->slope * outward <= 0) return std::nullopt;
    const std::optional<double> in = Crossing(*line, face), out = Crossing(*line, *rim);
    if (!in || !out || outward * (*out - *in) <= 0) return std::nullopt;
    // Only the points within reach of the junctions tell the candidates apart.
    std::vector<cv::Point2d> near;
    const double low = std::min(*in, *out) - options.refine_px - 1,
                 high = std::max(*in, *out) + options.refine_px + 1;
    for (const cv::Point2d& s : all[side]) {
      if (s.x >= low && s.x <= high) near.push_back(s);
    }
    double best_in = *in, best_out = *out;
    double best = SideProfileCost(near, face, *rim, outward, best_in, best_out, options.profile_cap_px);
    for (const double step : {0.5, 0.1}) {
      const double reach = step == 0.5 ? options.refine_px : 0.5;
      const double in0 = best_in, out0 = best_out;
      for (double di = -reach; di <= reach + 1e-9; di += step) {
        for (double dout = -reach; dout <= reach + 1e-9; dout += step) {
          const double i = in0 + di, o = out0 + dout;
          if (outward * (o - i) <= 1) continue;
          const double cost = SideProfileCost(near, face, *rim, outward, i, o, options.profile_cap_px);
          if (cost < best) {
            best = cost;
            best_in = i;
            best_out = o;
          }
        }
      }
    }
    inner[side] = best_in;
    outer[side] = best_out;
  }
  return RingEdges{outer[0], inner[0], inner[1], outer[1]};
}

bool Ordered(const RingEdges& e) { return e.e1 < e.e2 && e.e2 < e.e3 && e.e3 < e.e4; }

// One camera's side of the depth map: the map, the rectified pixel of its cell (0, 0)'s
// corner, the points at their rectified pixels in this camera with their depth (x, y px;
// Z mm), the rectified ROI image with the rectified pixel of its (0, 0), and the other
// camera's rectified ROI image (the same rows) with its (0, 0): a point at column x here is
// at x - disparity_sign * d there (left view: +1). The midlines span the left ROI's size
// from the map's corner.
struct View {
  const cv::Mat& depth_mm;
  cv::Point origin_px;
  std::vector<cv::Point3d> points_px_mm;
  const cv::Mat& image;
  cv::Point image_origin_px;
  const cv::Mat& other_image;
  cv::Point other_image_origin_px;
  int disparity_sign;
  cv::Size window_px;
};

// Stage 3's dense matches near a midline (section 2.3: "we can extract the matching points of
// the dense cone near the center line"; the feature matches there are sparse): every pixel of
// the rows (columns) within range_px of the midline through `center_px` matched along the
// other view's same row over the disparities of the drogue's depth layers, the front's - t
// to the back's + t (MatchRowsDense, row_zncc.h; (2 h + 1)^2 patches, h =
// dense_patch_half_px), kept where the ZNCC is at least dense_min_zncc. The matches at their
// pixels in this view, with their depth (x, y px; Z mm).
std::vector<cv::Point3d> DenseMidlineMatches(const PaperCenterOptions& options, const View& view,
                                             const Rectification& rect, const RingDepth& ring,
                                             Axis axis, cv::Point2d center_px, int range_px) {
  std::vector<cv::Point3d> matches;
  if (!ring.layered) return matches;
  const int h = options.dense_patch_half_px;
  const int middle = static_cast<int>(std::lround(axis == Axis::kHorizontal ? center_px.y : center_px.x));
  const cv::Rect band = axis == Axis::kHorizontal
                            ? cv::Rect(view.origin_px.x, middle - range_px, view.window_px.width, 2 * range_px + 1)
                            : cv::Rect(middle - range_px, view.origin_px.y, 2 * range_px + 1, view.window_px.height);
  // The band in the image's pixels, where its patches fit.
  const cv::Rect region = (band - view.image_origin_px) &
                          cv::Rect(h, h, view.image.cols - 2 * h, view.image.rows - 2 * h);
  if (region.empty()) return matches;
  const int d_min = static_cast<int>(std::floor(rect.DisparityAtDepth(ring.back_mm + ring.t_mm)));
  const int d_max = static_cast<int>(std::ceil(rect.DisparityAtDepth(std::max(ring.front_mm - ring.t_mm, 1.0))));
  const DenseRowMatches dense =
      MatchRowsDense(view.image, view.other_image, region,
                     view.image_origin_px.x - view.other_image_origin_px.x, view.disparity_sign,
                     d_min, d_max, h);
  for (int i = 0; i < region.height; ++i) {
    for (int j = 0; j < region.width; ++j) {
      const double disparity = dense.disparity_px.at<double>(i, j);
      if (dense.zncc.at<double>(i, j) < options.dense_min_zncc || !(disparity > 0)) continue;
      matches.emplace_back(region.x + j + view.image_origin_px.x, region.y + i + view.image_origin_px.y,
                           rect.DepthAtDisparity(disparity));
    }
  }
  return matches;
}

// Stages 2 (and 3) on one view: the center in its rectified pixels, the midline fits in
// `horizontal` and `vertical`; nullopt with `message` when a stage fails.
std::optional<cv::Point2d> CenterOfView(const PaperCenterOptions& options, const View& view,
                                        const Rectification& rect, int grid_factor, MidlineFit& horizontal,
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
  // Stage 3: the feature and dense matches near the ROI's midlines.
  const cv::Point2d roi_middle =
      cv::Point2d(view.origin_px) + 0.5 * cv::Point2d(view.window_px.width - 1, view.window_px.height - 1);
  cv::Point2d refined;
  for (Axis axis : {Axis::kHorizontal, Axis::kVertical}) {
    const bool is_horizontal = axis == Axis::kHorizontal;
    MidlineFit& line = is_horizontal ? horizontal : vertical;
    const int narrow_px = grid_factor * (is_horizontal ? options.x_range_cells : options.y_range_cells);
    const int wide_px = grid_factor * options.y_range_cells;
    std::vector<cv::Point3d> points = DenseMidlineMatches(options, view, rect, ring, axis, roi_middle, wide_px);
    points.insert(points.end(), view.points_px_mm.begin(), view.points_px_mm.end());
    const std::vector<cv::Point2d> narrow =
        BandSamples(points, view.origin_px, axis, roi_middle, narrow_px);
    const std::vector<cv::Point2d> wide =
        BandSamples(points, view.origin_px, axis, roi_middle, wide_px);
    // The coupling face's extent along the midline: its points over the wider band (those
    // within a quarter of t of the face's depth, the median depth of the points within t of
    // back_mm), from the 5th to the 95th percentile of their positions (a stray match at the
    // face's depth lies anywhere); the face's image reaches farthest on the row (column)
    // through its center, which lies in the band.
    std::vector<double> back_depths, back_positions;
    for (const cv::Point2d& p : wide) {
      if (ring.layered && std::abs(p.y - ring.back_mm) <= ring.t_mm) back_depths.push_back(p.y);
    }
    if (!back_depths.empty()) {
      const double face_mm = Percentile(back_depths, 50);
      for (const cv::Point2d& p : wide) {
        if (std::abs(p.y - face_mm) <= 0.25 * ring.t_mm) back_positions.push_back(p.x);
      }
    }
    // The middle of the ring: of the face's extent, or, without a face point, of stage 2's
    // two peaks.
    std::optional<double> split;
    if (!back_positions.empty()) {
      split = 0.5 * (Percentile(back_positions, 5) + Percentile(back_positions, 95));
    } else if (line.fit.success) {
      split = g * (line.fit.model.mean1 + line.fit.model.mean2) / 2;
    }
    const std::optional<RingEdges> edges =
        split ? Stage3Edges(options, narrow, wide, ring, *split, rect) : std::nullopt;
    if (!edges || !Ordered(*edges)) {
      message = std::string("stage 3: no ring cone in depth on the ") +
                (is_horizontal ? "horizontal" : "vertical") + " midline";
      return std::nullopt;
    }
    line.edges_px = *edges;
    line.points_px = narrow;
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
  CheckInput(min_wall_points >= 2, "paper: min_wall_points must be >= 2");
  CheckInput(min_wall_span_px > 0, "paper: min_wall_span_px must be positive");
  CheckInput(disparity_noise_px > 0, "paper: disparity_noise_px must be positive");
  CheckInput(profile_cap_px > 0, "paper: profile_cap_px must be positive");
  CheckInput(refine_px >= 0, "paper: refine_px must be non-negative");
  CheckInput(dense_patch_half_px >= 1, "paper: dense_patch_half_px must be >= 1");
  CheckInput(dense_min_zncc > -1 && dense_min_zncc < 1, "paper: dense_min_zncc must be in (-1, 1)");
  CheckInput(depth_quantile >= 0 && depth_quantile < 0.5,
             "paper: depth_quantile must be in [0, 0.5)");
  CheckInput(ring_depth_margin >= 0 && ring_depth_margin < 0.5,
             "paper: ring_depth_margin must be in [0, 0.5)");
  CheckInput(min_ring_depth_span_mm >= 0, "paper: min_ring_depth_span_mm must be >= 0");
  CheckInput(drogue_depth_mm > 0, "paper: drogue_depth_mm must be positive");
  CheckInput(max_row_disagreement_px >= 0, "paper: max_row_disagreement_px must be non-negative");
  fit.Check();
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
  const View left{depth.depth_mm, depth.origin_px,  std::move(left_points),
                  input.roi.left, input.roi.left_roi_rect_px.tl(), input.roi.right,
                  input.roi.right_roi_rect_px.tl(), 1, window};
  PaperDiagnostics& midlines = result.diagnostics.emplace<PaperDiagnostics>();
  const std::optional<cv::Point2d> left_center = CenterOfView(
      options_, left, input.rect, depth.grid_factor, midlines.horizontal, midlines.vertical, result.message);
  if (!left_center) {
    result.message = "paper: " + result.message;
    return result;
  }
  result.center_px = RectifiedToRaw(input.rig, input.rect, Camera::kLeft, {*left_center})[0];
  result.success = true;
  // The 3D point: the same procedure on the right view, the two centers triangulated.
  const View right{depth.right_depth_mm, depth.right_origin_px, std::move(right_points),
                   input.roi.right, input.roi.right_roi_rect_px.tl(), input.roi.left,
                   input.roi.left_roi_rect_px.tl(), -1, window};
  MidlineFit right_horizontal, right_vertical;
  std::string right_message;
  const std::optional<cv::Point2d> right_center =
      CenterOfView(options_, right, input.rect, depth.grid_factor, right_horizontal, right_vertical,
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
