#include "drogue/center/hole_finding.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include <opencv2/imgproc.hpp>

#include "drogue/util/error.h"
#include "drogue/util/image.h"

namespace drogue {
namespace {

// The points the ellipse fit kept: those within its final outlier threshold.
std::vector<cv::Point2d> EllipseInliers(const EllipseFitOptions& options, const EllipseFitResult& e,
                                        const std::vector<cv::Point2d>& points) {
  std::vector<double> distances;
  const SampsonDistanceTo distance(e);
  for (const cv::Point2d& p : points) distances.push_back(distance(p));
  std::vector<double> sorted = distances;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double max_distance = std::max(options.outlier_min_distance_px,
                                       options.outlier_median_factor * sorted[sorted.size() / 2]);
  std::vector<cv::Point2d> inliers;
  for (size_t i = 0; i < points.size(); ++i) {
    if (distances[i] <= max_distance) inliers.push_back(points[i]);
  }
  return inliers;
}

// The candidate edge points of one ray, the likeliest first (front()): for the hole the
// dark-to-bright edges walking outwards from the first one strong enough relative to the
// ray's strongest; for the outline its strong edges (OutlineRayEdges), the one nearest the
// expected ellipse first.
using RayEdges = std::vector<cv::Point2d>;

// RayEdges on each ray from `guess_px` that has an edge strong enough (absolutely).
std::vector<RayEdges> DarkToBrightEdges(const HoleFindingOptions& options, const cv::Mat& image,
                                        cv::Point2d guess_px, double max_radius_px) {
  SubpixelEdgeOptions edge;
  edge.min_strength = options.min_edge_strength;
  edge.smoothing_px = options.edge_smoothing_px;
  edge.polarity = EdgePolarity::kDarkToBright;
  edge.position = options.hole_edge_position;
  std::vector<RayEdges> rays;
  for (int r = 0; r < options.num_rays; ++r) {
    const double angle = 2 * CV_PI * r / options.num_rays;
    const cv::Point2d direction(std::cos(angle), std::sin(angle));
    const std::vector<SubpixelEdge> edges =
        FindSubpixelEdges(edge, SampleLine(image, guess_px + options.hole_min_radius_px * direction,
                                           guess_px + max_radius_px * direction, 1.0));
    double strongest = 0;
    for (const SubpixelEdge& e : edges) strongest = std::max(strongest, e.strength);
    for (size_t i = 0; i < edges.size(); ++i) {
      if (edges[i].strength < options.min_relative_strength * strongest) continue;
      RayEdges ray;
      for (size_t j = i; j < edges.size(); ++j) ray.push_back(edges[j].point_px);
      rays.push_back(std::move(ray));
      break;
    }
  }
  return rays;
}

std::vector<cv::Point2d> FirstEdges(const std::vector<RayEdges>& rays) {
  std::vector<cv::Point2d> points;
  for (const RayEdges& ray : rays) points.push_back(ray.front());
  return points;
}

// An ellipse's edge points, robust to a cluster of wrong first edges (the hole's: a lit part
// of the bore, a glint in it; the outline's: background or texture edges nearer the
// expected ellipse than the outline): of at most ransac_iterations ellipses through 6
// random first edges (seeded, so repeatable), the one whose rays' nearest candidates are
// closest, with a distance counted at most blob_fit_distance_px (MSAC; a precise fit beats
// one that passes near more points); on each ray the candidate nearest it if within that
// distance. Sampling stops at an ellipse that stop_fraction of the rays support (the hole's
// 0.95). None when no sample fits.
std::vector<cv::Point2d> MsacEllipsePoints(const HoleFindingOptions& options,
                                           const std::vector<RayEdges>& rays,
                                           double stop_fraction = 0.95) {
  constexpr int kSample = 6;
  const int n = static_cast<int>(rays.size());
  if (n <= kSample) return {};
  const double max_px = options.blob_fit_distance_px;
  EllipseFitOptions exact = options.ellipse;
  exact.min_points = kSample;
  exact.max_outlier_rounds = 0;
  cv::RNG rng(0x5eed);
  std::vector<cv::Point2d> best;
  double best_cost = n * max_px * max_px;
  for (int it = 0; it < options.ransac_iterations; ++it) {
    std::vector<int> indices;
    while (static_cast<int>(indices.size()) < kSample) {
      const int i = rng.uniform(0, n);
      if (std::find(indices.begin(), indices.end(), i) == indices.end()) indices.push_back(i);
    }
    std::vector<cv::Point2d> sample;
    for (int i : indices) sample.push_back(rays[i].front());
    const EllipseFitResult e = FitEllipseToPoints(exact, sample);
    if (!e.success) continue;
    const SampsonDistanceTo distance(e);
    std::vector<cv::Point2d> supported;
    double cost = 0;
    for (const RayEdges& ray : rays) {
      double nearest_px = max_px;
      std::optional<cv::Point2d> point;
      for (const cv::Point2d& p : ray) {
        const double d = distance(p);
        if (d <= nearest_px) {
          nearest_px = d;
          point = p;
        }
      }
      cost += nearest_px * nearest_px;
      if (point) supported.push_back(*point);
    }
    if (cost < best_cost) {
      best_cost = cost;
      best = std::move(supported);
      if (best.size() >= stop_fraction * n) break;
    }
  }
  if (best.size() <= kSample) best.clear();
  return best;
}

// MsacEllipsePoints, or the first edges when it finds none or ransac_iterations is 0.
std::vector<cv::Point2d> RobustEllipsePoints(const HoleFindingOptions& options,
                                             const std::vector<RayEdges>& rays,
                                             double stop_fraction = 0.95) {
  std::vector<cv::Point2d> points;
  if (options.ransac_iterations > 0) points = MsacEllipsePoints(options, rays, stop_fraction);
  return points.empty() ? FirstEdges(rays) : points;
}

// Distance from an ellipse's center to the ellipse along `direction` (unit), px.
double EllipseRadiusPx(const EllipseFitResult& e, cv::Point2d direction) {
  const double angle = e.angle_deg * CV_PI / 180;
  const double x = std::cos(angle) * direction.x + std::sin(angle) * direction.y;
  const double y = -std::sin(angle) * direction.x + std::cos(angle) * direction.y;
  return 1 / std::hypot(x / e.semi_axis1_px, y / e.semi_axis2_px);
}

// The edges on each ray from `origin` (between min_radius_px and max_radius_px, ending
// kBorderPx inside the image) of at least `min_relative_strength` of the ray's strongest,
// outwards; rays without one are left out.
std::vector<RayEdges> OutlineRayEdges(const HoleFindingOptions& options, const cv::Mat& image,
                                      cv::Point2d origin, double min_radius_px,
                                      double max_radius_px, double min_relative_strength) {
  constexpr double kBorderPx = 3;
  SubpixelEdgeOptions edge;
  edge.min_strength = options.min_edge_strength;
  edge.smoothing_px = options.edge_smoothing_px;
  std::vector<RayEdges> rays;
  for (int r = 0; r < options.num_rays; ++r) {
    const double angle = 2 * CV_PI * r / options.num_rays;
    const cv::Point2d direction(std::cos(angle), std::sin(angle));
    double end_px = max_radius_px;
    if (direction.x > 1e-9)
      end_px = std::min(end_px, (image.cols - 1 - kBorderPx - origin.x) / direction.x);
    if (direction.x < -1e-9) end_px = std::min(end_px, (kBorderPx - origin.x) / direction.x);
    if (direction.y > 1e-9)
      end_px = std::min(end_px, (image.rows - 1 - kBorderPx - origin.y) / direction.y);
    if (direction.y < -1e-9) end_px = std::min(end_px, (kBorderPx - origin.y) / direction.y);
    if (end_px < min_radius_px + 5) continue;
    std::vector<SubpixelEdge> edges = FindSubpixelEdges(
        edge, SampleLine(image, origin + min_radius_px * direction, origin + end_px * direction, 1.0));
    double strongest = 0;
    for (const SubpixelEdge& e : edges) strongest = std::max(strongest, e.strength);
    RayEdges ray;
    for (const SubpixelEdge& e : edges)
      if (e.strength >= min_relative_strength * strongest) ray.push_back(e.point_px);
    if (!ray.empty()) rays.push_back(std::move(ray));
  }
  return rays;
}

// Moves each ray's edge nearest to `expected` (along the ray from its center) to front().
void NearestToEllipseFirst(const EllipseFitResult& expected, std::vector<RayEdges>& rays) {
  auto distance = [&](cv::Point2d p) {
    const cv::Point2d d = p - expected.center_px;
    const double r = std::hypot(d.x, d.y);
    return r > 0 ? std::abs(r - EllipseRadiusPx(expected, d / r))
                 : EllipseRadiusPx(expected, {1, 0});
  };
  auto nearer = [&](cv::Point2d a, cv::Point2d b) { return distance(a) < distance(b); };
  for (RayEdges& ray : rays)
    std::iter_swap(ray.begin(), std::min_element(ray.begin(), ray.end(), nearer));
}

// An edge's gradient peak on the line from `center_px` through the edge point `edge_px`:
// the line's direction and, along it from the edge point, px, where the peak falls to half
// before it, its top (searched within `peak_within_px` of the edge point), and where it
// falls to half after it (HalfMaximumCrossings); the profile spans kEdgeHalfLengthPx each
// side, sampled every `step_px`. nullopt where not measured.
constexpr double kEdgeHalfLengthPx = 6;
struct EdgeFlanks {
  cv::Point2d direction;
  double before_px = 0, peak_px = 0, after_px = 0;
};
std::optional<EdgeFlanks> MeasureEdgeFlanks(const HoleFindingOptions& options,
                                            const cv::Mat& image, cv::Point2d center_px,
                                            cv::Point2d edge_px, double step_px,
                                            double peak_within_px) {
  const cv::Point2d d = edge_px - center_px;
  const double length = std::hypot(d.x, d.y);
  if (!(length > 0)) return std::nullopt;
  const cv::Point2d direction = d / length;
  const LineProfile profile = SampleLine(image, edge_px - kEdgeHalfLengthPx * direction,
                                         edge_px + kEdgeHalfLengthPx * direction, step_px);
  const std::vector<double> gradient = GradientAlongLine(profile, options.edge_smoothing_px);
  const int middle = static_cast<int>(std::lround(kEdgeHalfLengthPx / step_px));
  const int reach = static_cast<int>(std::lround(peak_within_px / step_px));
  const auto first = gradient.begin() + std::max(0, middle - reach);
  const auto last = gradient.begin() + std::min(static_cast<int>(gradient.size()) - 1, middle + reach);
  const int peak = static_cast<int>(std::max_element(first, last + 1) - gradient.begin());
  const std::optional<std::pair<double, double>> crossings = HalfMaximumCrossings(gradient, peak);
  if (!crossings) return std::nullopt;
  auto px = [&](double sample) { return sample * step_px - kEdgeHalfLengthPx; };
  return EdgeFlanks{direction, px(crossings->first), px(peak), px(crossings->second)};
}

}  // namespace

void HoleFindingOptions::Check() const {
  auto fraction = [](double v) { return std::isfinite(v) && v > 0 && v <= 1; };
  CheckInput(std::isfinite(min_blob_contrast) && min_blob_contrast > 0,
             "stereo-model: hole.min_blob_contrast must be positive");
  CheckInput(max_blob_candidates >= 1,
             "stereo-model: hole.max_blob_candidates must be at least 1");
  CheckInput(std::isfinite(blob_fit_distance_px) && blob_fit_distance_px > 0,
             "stereo-model: hole.blob_fit_distance_px must be positive");
  CheckInput(fraction(blob_blur_fraction),
             "stereo-model: hole.blob_blur_fraction must be in (0, 1]");
  CheckInput(fraction(blob_search_fraction),
             "stereo-model: hole.blob_search_fraction must be in (0, 1]");
  CheckInput(num_rays >= 8, "stereo-model: hole.num_rays must be at least 8");
  CheckInput(std::isfinite(hole_min_radius_px) && hole_min_radius_px >= 0,
             "stereo-model: hole.hole_min_radius_px must be >= 0");
  CheckInput(fraction(hole_max_radius_fraction),
             "stereo-model: hole.hole_max_radius_fraction must be in (0, 1]");
  CheckInput(hole_iterations >= 1, "stereo-model: hole.hole_iterations must be at least 1");
  CheckInput(std::isfinite(min_edge_strength) && min_edge_strength > 0,
             "stereo-model: hole.min_edge_strength must be positive");
  CheckInput(std::isfinite(min_relative_strength) && min_relative_strength >= 0 &&
                 min_relative_strength <= 1,
             "stereo-model: hole.min_relative_strength must be in [0, 1]");
  CheckInput(std::isfinite(near_min_relative_strength) && near_min_relative_strength >= 0 &&
                 near_min_relative_strength <= 1,
             "stereo-model: hole.near_min_relative_strength must be in [0, 1]");
  CheckInput(std::isfinite(edge_smoothing_px) && edge_smoothing_px >= 0,
             "stereo-model: hole.edge_smoothing_px must be >= 0");
  CheckInput(std::isfinite(max_edge_width_ratio) && max_edge_width_ratio >= 1,
             "stereo-model: hole.max_edge_width_ratio must be >= 1");
  ellipse.Check();
  CheckInput(ransac_iterations >= 0, "stereo-model: hole.ransac_iterations must be >= 0");
  CheckInput(fraction(min_inlier_fraction),
             "stereo-model: hole.min_inlier_fraction must be in (0, 1]");
  CheckInput(!outline_box_fractions.empty() &&
                 std::all_of(outline_box_fractions.begin(), outline_box_fractions.end(),
                             [](double f) { return std::isfinite(f) && f > 0; }),
             "stereo-model: hole.outline_box_fractions must be positive");
  CheckInput(
      outline_min_radius_fraction > 0 && outline_max_radius_fraction > outline_min_radius_fraction,
      "stereo-model: need 0 < hole.outline_min_radius_fraction < hole.outline_max_radius_fraction");
}

std::vector<DarkBlob> FindDarkBlobs(const HoleFindingOptions& options, const cv::Mat& roi) {
  const double sigma_px = options.blob_blur_fraction * std::min(roi.cols, roi.rows);
  const int reduction = std::max(1, static_cast<int>(sigma_px / 2));
  cv::Mat reduced, center, surround;
  ReduceImage(roi, reduction).convertTo(reduced, CV_32F);
  const double sigma = std::max(0.5, sigma_px / reduction);
  cv::GaussianBlur(reduced, center, cv::Size(), sigma);
  cv::GaussianBlur(reduced, surround, cv::Size(), 3 * sigma);
  const cv::Mat contrast = surround - center;
  cv::Mat dilated;
  const int window = 2 * static_cast<int>(std::ceil(sigma)) + 1;
  cv::dilate(contrast, dilated,
             cv::getStructuringElement(cv::MORPH_RECT, cv::Size(window, window)));
  const double margin = (1 - options.blob_search_fraction) / 2;
  std::vector<DarkBlob> blobs;
  for (int y = static_cast<int>(margin * contrast.rows); y < (1 - margin) * contrast.rows; ++y) {
    for (int x = static_cast<int>(margin * contrast.cols); x < (1 - margin) * contrast.cols; ++x) {
      const float value = contrast.at<float>(y, x);
      if (value < dilated.at<float>(y, x) || value < options.min_blob_contrast) continue;
      // Reduced pixel i covers full pixels [i r, (i + 1) r): its center is at (i + 0.5) r - 0.5.
      blobs.push_back({{(x + 0.5) * reduction - 0.5, (y + 0.5) * reduction - 0.5}, value});
    }
  }
  const cv::Point2d roi_center((roi.cols - 1) / 2.0, (roi.rows - 1) / 2.0);
  std::sort(blobs.begin(), blobs.end(), [&](const DarkBlob& a, const DarkBlob& b) {
    return cv::norm(a.center_px - roi_center) < cv::norm(b.center_px - roi_center);
  });
  if (static_cast<int>(blobs.size()) > options.max_blob_candidates)
    blobs.resize(options.max_blob_candidates);
  return blobs;
}

double HoleMaxRadiusPx(const HoleFindingOptions& options, cv::Size roi_size) {
  return options.hole_max_radius_fraction * std::min(roi_size.width, roi_size.height) / 2;
}

bool HasEnoughInliers(const HoleFindingOptions& options, const ImageEllipse& e) {
  return static_cast<int>(e.inliers_px.size()) >= options.min_inlier_fraction * options.num_rays;
}

double EdgeBlurAnisotropy(const HoleFindingOptions& options, const cv::Mat& image,
                          const ImageEllipse& e) {
  cv::Mat normal = cv::Mat::zeros(3, 3, CV_64F), rhs = cv::Mat::zeros(3, 1, CV_64F);
  for (const cv::Point2d& p : e.inliers_px) {
    const std::optional<EdgeFlanks> f =
        MeasureEdgeFlanks(options, image, e.ellipse.center_px, p, 1.0, kEdgeHalfLengthPx);
    if (!f) continue;
    const double width = f->after_px - f->before_px;
    const double t = 2 * std::atan2(f->direction.y, f->direction.x);
    const double basis[3] = {1, std::cos(t), std::sin(t)};
    for (int i = 0; i < 3; ++i) {
      rhs.at<double>(i) += basis[i] * width * width;
      for (int j = 0; j < 3; ++j) normal.at<double>(i, j) += basis[i] * basis[j];
    }
  }
  cv::Mat abc;
  if (!cv::solve(normal, rhs, abc, cv::DECOMP_CHOLESKY) || !(abc.at<double>(0) > 0))
    return std::numeric_limits<double>::infinity();
  return std::hypot(abc.at<double>(1), abc.at<double>(2)) / abc.at<double>(0);
}

FlankEdges SharperFlankEdges(const HoleFindingOptions& options, const cv::Mat& image,
                             const ImageEllipse& e) {
  // Half-pixel samples; the peak within half the profile of the edge point.
  std::vector<std::optional<EdgeFlanks>> flanks;
  std::vector<double> widths_px;
  for (const cv::Point2d& p : e.inliers_px) {
    flanks.push_back(
        MeasureEdgeFlanks(options, image, e.ellipse.center_px, p, 0.5, kEdgeHalfLengthPx / 2));
    if (flanks.back()) widths_px.push_back(flanks.back()->after_px - flanks.back()->before_px);
  }
  FlankEdges out{e.inliers_px, 0};
  if (widths_px.empty()) return out;
  std::nth_element(widths_px.begin(), widths_px.begin() + widths_px.size() / 2, widths_px.end());
  const double median_px = widths_px[widths_px.size() / 2];
  for (size_t i = 0; i < flanks.size(); ++i) {
    if (!flanks[i]) continue;
    const EdgeFlanks& f = *flanks[i];
    if (f.after_px - f.before_px <= options.max_edge_width_ratio * median_px) continue;
    const double position_px = f.after_px - f.peak_px < f.peak_px - f.before_px
                                   ? f.after_px - median_px / 2
                                   : f.before_px + median_px / 2;
    out.points_px[i] += position_px * f.direction;
    ++out.moved;
  }
  return out;
}

ImageEllipse FitHoleEllipse(const HoleFindingOptions& options, const cv::Mat& image,
                            cv::Point2d guess_px, double max_radius_px) {
  ImageEllipse out;
  for (int i = 0; i < options.hole_iterations; ++i) {
    const std::vector<cv::Point2d> points =
        RobustEllipsePoints(options, DarkToBrightEdges(options, image, guess_px, max_radius_px));
    out.ellipse = FitEllipseToPoints(options.ellipse, points);
    if (!out.ellipse.success) {
      out.message = "hole ellipse: " + out.ellipse.message;
      return out;
    }
    guess_px = out.ellipse.center_px;
    if (i + 1 == options.hole_iterations) {
      out.inliers_px = EllipseInliers(options.ellipse, out.ellipse, points);
    }
  }
  out.success = true;
  return out;
}

ImageEllipse FitHoleEllipseAtBestBlob(const HoleFindingOptions& options, const cv::Mat& image,
                                      const std::vector<DarkBlob>& blobs, double max_radius_px) {
  HoleFindingOptions one_round = options;
  one_round.hole_iterations = 1;
  if (!options.robust_blob_scores) one_round.ransac_iterations = 0;
  ImageEllipse best;
  int best_score = 0;
  for (const DarkBlob& blob : blobs) {
    ImageEllipse candidate = FitHoleEllipse(one_round, image, blob.center_px, max_radius_px);
    if (!candidate.success) continue;
    const SampsonDistanceTo distance(candidate.ellipse);
    const int score = static_cast<int>(
        std::count_if(candidate.inliers_px.begin(), candidate.inliers_px.end(),
                      [&](cv::Point2d p) { return distance(p) <= options.blob_fit_distance_px; }));
    if (score > best_score) {
      best = std::move(candidate);
      best_score = score;
    }
    if (best_score >= 0.9 * options.num_rays) break;
  }
  if (!best.success || options.hole_iterations == 1) return best;
  HoleFindingOptions remaining = options;
  remaining.hole_iterations = options.hole_iterations - 1;
  return FitHoleEllipse(remaining, image, best.ellipse.center_px, max_radius_px);
}

ImageEllipse FitOutlineEllipse(const HoleFindingOptions& options, const cv::Mat& image,
                               cv::Point2d origin_px, cv::Size roi_size,
                               const std::optional<EllipseFitResult>& near_px) {
  ImageEllipse out;
  const double min_radius_px =
      options.outline_min_radius_fraction * std::min(roi_size.width, roi_size.height) / 2;
  const double max_radius_px =
      options.outline_max_radius_fraction * std::max(roi_size.width, roi_size.height) / 2;
  const int rounds = near_px ? 2 : 3;
  EllipseFitResult expected = near_px.value_or(EllipseFitResult{});
  if (!near_px) expected.center_px = origin_px;
  auto scaled = [&](double fraction) {
    expected.semi_axis1_px = fraction * roi_size.width / 2;
    expected.semi_axis2_px = fraction * roi_size.height / 2;
  };
  // Sampling stops at an ellipse 70% of the rays support: struts, background and the ROI's
  // border leave an outline 70-90%, and the later rounds refine it.
  constexpr double kStopFraction = 0.7;
  for (int round = 0; round < rounds; ++round) {
    std::vector<RayEdges> rays = OutlineRayEdges(
        options, image, expected.center_px, min_radius_px, max_radius_px,
        near_px ? options.near_min_relative_strength : options.min_relative_strength);
    std::vector<cv::Point2d> points;
    if (round == 0 && !near_px) {
      // The outline's size is the ROI's only roughly (see the header).
      std::vector<double> fractions = options.outline_box_fractions;
      std::sort(fractions.rbegin(), fractions.rend());
      for (double fraction : fractions) {
        scaled(fraction);
        NearestToEllipseFirst(expected, rays);
        std::vector<cv::Point2d> supported =
            options.ransac_iterations > 0 ? MsacEllipsePoints(options, rays, kStopFraction)
                                          : FirstEdges(rays);
        if (supported.size() > points.size()) points = std::move(supported);
        if (points.size() >= options.min_inlier_fraction * options.num_rays) break;
      }
    } else {
      NearestToEllipseFirst(expected, rays);
      points = round == 0 ? RobustEllipsePoints(options, rays, kStopFraction) : FirstEdges(rays);
    }
    out.ellipse = FitEllipseToPoints(options.ellipse, points);
    if (!out.ellipse.success) {
      out.message = "outline ellipse: " + out.ellipse.message;
      return out;
    }
    out.inliers_px = EllipseInliers(options.ellipse, out.ellipse, points);
    expected = out.ellipse;
  }
  out.success = HasEnoughInliers(options, out);
  if (!out.success) out.message = "outline: too few inlier edge points";
  return out;
}

}  // namespace drogue
