#include "drogue/center/subpixel_edges.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "drogue/util/error.h"

namespace drogue {
namespace {

// CheckInput without building the message string unless the check fails: these functions
// run a few hundred times per frame.
void Require(bool condition, const char* message) {
  if (!condition) throw InputError(message);
}

double PixelAt(const cv::Mat& gray, int x, int y) {
  x = std::clamp(x, 0, gray.cols - 1);
  y = std::clamp(y, 0, gray.rows - 1);
  switch (gray.depth()) {
    case CV_8U: return gray.at<uchar>(y, x);
    case CV_32F: return gray.at<float>(y, x);
    default: return gray.at<double>(y, x);
  }
}

double Bilinear(const cv::Mat& gray, cv::Point2d p) {
  // Truncation is the floor for non-negative coordinates, and much cheaper.
  const int x0 = p.x >= 0 ? static_cast<int>(p.x) : static_cast<int>(std::floor(p.x));
  const int y0 = p.y >= 0 ? static_cast<int>(p.y) : static_cast<int>(std::floor(p.y));
  const double fx = p.x - x0, fy = p.y - y0;
  // The common case, 8-bit and all four pixels inside: direct reads, the same arithmetic.
  if (gray.depth() == CV_8U && x0 >= 0 && y0 >= 0 && x0 + 1 < gray.cols && y0 + 1 < gray.rows) {
    const uchar* row0 = gray.ptr<uchar>(y0) + x0;
    const uchar* row1 = gray.ptr<uchar>(y0 + 1) + x0;
    return (1 - fy) * ((1 - fx) * row0[0] + fx * row0[1]) +
           fy * ((1 - fx) * row1[0] + fx * row1[1]);
  }
  return (1 - fy) * ((1 - fx) * PixelAt(gray, x0, y0) + fx * PixelAt(gray, x0 + 1, y0)) +
         fy * ((1 - fx) * PixelAt(gray, x0, y0 + 1) + fx * PixelAt(gray, x0 + 1, y0 + 1));
}

// Offset of the vertex of the parabola through (-1, a), (0, b), (1, c), in steps.
double ParabolaVertex(double a, double b, double c) {
  const double curvature = a - 2 * b + c;
  return curvature < 0 ? 0.5 * (a - c) / curvature : 0.0;
}

// Where `g` (a gradient, the edge's peak positive at `peak`) crosses `level` on each side of
// the peak, samples; false when a crossing is not between samples of [1, size - 2] (the
// ends are set to 0, GradientAlongLine) or a side passes a value above the peak's.
bool LevelCrossings(const std::vector<double>& g, int peak, double level, double& left,
                    double& right) {
  const int last = static_cast<int>(g.size()) - 2;
  int i = peak;
  while (i > 1 && g[i - 1] > level) {
    if (g[--i] > g[peak]) return false;
  }
  int j = peak;
  while (j < last && g[j + 1] > level) {
    if (g[++j] > g[peak]) return false;
  }
  if (i < 2 || j >= last) return false;
  left = i - 1 + (level - g[i - 1]) / (g[i] - g[i - 1]);
  right = j + (g[j] - level) / (g[j] - g[j + 1]);
  return true;
}

// Linear interpolation of `g` at `x`, samples (0 <= x <= size - 1).
double At(const std::vector<double>& g, double x) {
  const int i = std::min(static_cast<int>(x), static_cast<int>(g.size()) - 2);
  return g[i] + (x - i) * (g[i + 1] - g[i]);
}

// EdgePosition::kHalfMaximumMiddle of the peak of `g` (positive there) at `peak`, samples;
// nullopt where the width is not measured.
std::optional<double> HalfMaximumMiddle(const std::vector<double>& g, int peak) {
  const std::optional<std::pair<double, double>> crossings = HalfMaximumCrossings(g, peak);
  if (!crossings) return std::nullopt;
  double left = crossings->first, right = crossings->second;
  // The baseline's ends: 1.5 half-widths beyond the width, 2.9 sigma from a Gaussian peak's
  // top, where it has fallen to about 1% of it.
  const double margin = 1.5 * (right - left) / 2;
  const double from = left - margin, to = right + margin;
  if (from < 1 || to > static_cast<double>(g.size()) - 2) return std::nullopt;
  const double base_from = At(g, from), base_to = At(g, to);
  const int first = static_cast<int>(std::ceil(from)), last = static_cast<int>(std::floor(to));
  // The baseline's rise from `from` (0) to `to` (1) at each sample of [first, last].
  std::vector<double> rise(last - first + 1);
  for (int i = first; i <= last; ++i) rise[i - first] = (i - from) / (to - from);
  std::vector<double> corrected = g;
  double middle = peak;
  for (int round = 0; round < 2; ++round) {
    for (int i = first; i <= last; ++i)
      corrected[i] = g[i] - (base_from + (base_to - base_from) * rise[i - first]);
    const int top = static_cast<int>(
        std::max_element(corrected.begin() + first, corrected.begin() + last + 1) -
        corrected.begin());
    if (top <= first || top >= last ||
        !LevelCrossings(corrected, top, corrected[top] / 2, left, right) || left < first ||
        right > last)
      return std::nullopt;
    middle = (left + right) / 2;
    // The next round's rise: the cumulative share of the peak above this baseline, each
    // sample counting half its own share (the midpoint of its interval).
    double total = 0;
    for (int i = first; i <= last; ++i) total += std::max(0.0, corrected[i]);
    double sum = 0;
    for (int i = first; i <= last; ++i) {
      const double share = std::max(0.0, corrected[i]);
      rise[i - first] = (sum + share / 2) / total;
      sum += share;
    }
  }
  return middle;
}

}  // namespace

std::optional<std::pair<double, double>> HalfMaximumCrossings(const std::vector<double>& gradient,
                                                               int peak) {
  double left, right;
  if (peak < 1 || peak + 1 >= static_cast<int>(gradient.size()) || !(gradient[peak] > 0) ||
      !LevelCrossings(gradient, peak, gradient[peak] / 2, left, right))
    return std::nullopt;
  return std::make_pair(left, right);
}

LineProfile SampleLine(const cv::Mat& gray, cv::Point2d from_px, cv::Point2d to_px,
                       double step_px) {
  Require(!gray.empty() && gray.channels() == 1 &&
                 (gray.depth() == CV_8U || gray.depth() == CV_32F || gray.depth() == CV_64F),
             "SampleLine: image must be a non-empty one-channel CV_8U, CV_32F or CV_64F image");
  Require(std::isfinite(step_px) && step_px > 0, "SampleLine: step_px must be positive");
  const double length_px = cv::norm(to_px - from_px);
  Require(std::isfinite(length_px) && length_px > 0, "SampleLine: segment has zero length");
  LineProfile profile;
  profile.from_px = from_px;
  profile.direction = (to_px - from_px) / length_px;
  profile.step_px = step_px;
  // The small epsilon keeps the end point when the length is a multiple of the step.
  const int num_samples = static_cast<int>(std::floor(length_px / step_px + 1e-9)) + 1;
  profile.values.resize(num_samples);
  for (int i = 0; i < num_samples; ++i) profile.values[i] = Bilinear(gray, profile.PointAt(i * step_px));
  return profile;
}

std::vector<double> GradientAlongLine(const LineProfile& profile, double smoothing_px) {
  Require(std::isfinite(smoothing_px) && smoothing_px >= 0,
             "GradientAlongLine: smoothing_px must be >= 0");
  std::vector<double> v = profile.values;
  const double sigma = smoothing_px / profile.step_px;  // in samples
  if (sigma > 0 && !v.empty()) {
    const int radius = static_cast<int>(std::ceil(3 * sigma));
    std::vector<double> kernel(2 * radius + 1);
    double sum = 0;
    for (int k = -radius; k <= radius; ++k) sum += kernel[k + radius] = std::exp(-0.5 * k * k / (sigma * sigma));
    const int n = static_cast<int>(v.size());
    const double* values = profile.values.data();
    for (int i = 0; i < n; ++i) {
      double smoothed = 0;
      if (i >= radius && i + radius < n) {  // no clamping needed inside
        for (int k = -radius; k <= radius; ++k) smoothed += kernel[k + radius] * values[i + k];
      } else {
        for (int k = -radius; k <= radius; ++k)
          smoothed += kernel[k + radius] * values[std::clamp(i + k, 0, n - 1)];
      }
      v[i] = smoothed / sum;
    }
  }
  std::vector<double> gradient(v.size(), 0.0);
  for (size_t i = 1; i + 1 < v.size(); ++i) gradient[i] = (v[i + 1] - v[i - 1]) / (2 * profile.step_px);
  return gradient;
}

void SubpixelEdgeOptions::Check() const {
  Require(std::isfinite(min_strength) && min_strength > 0,
             "SubpixelEdgeOptions.min_strength must be positive");
  Require(std::isfinite(smoothing_px) && smoothing_px >= 0,
             "SubpixelEdgeOptions.smoothing_px must be >= 0");
}

std::vector<SubpixelEdge> FindSubpixelEdges(const SubpixelEdgeOptions& options,
                                            const LineProfile& profile) {
  options.Check();
  const std::vector<double> gradient = GradientAlongLine(profile, options.smoothing_px);
  std::vector<double> negated;  // -gradient, for bright-to-dark edges' half-maximum middles
  std::vector<SubpixelEdge> edges;
  // Gradient ends are 0, so peaks are searched at 2 .. n-3 where both neighbours are real.
  for (size_t i = 2; i + 2 < gradient.size(); ++i) {
    const double a = std::abs(gradient[i - 1]), b = std::abs(gradient[i]), c = std::abs(gradient[i + 1]);
    if (b < options.min_strength || b < a || b <= c) continue;
    const EdgePolarity polarity = gradient[i] > 0 ? EdgePolarity::kDarkToBright : EdgePolarity::kBrightToDark;
    if (options.polarity != EdgePolarity::kAny && options.polarity != polarity) continue;
    double offset, strength;
    if (a > 0 && c > 0) {
      const double la = std::log(a), lb = std::log(b), lc = std::log(c);
      offset = ParabolaVertex(la, lb, lc);
      strength = std::exp(lb - 0.25 * (la - lc) * offset);
    } else {
      offset = ParabolaVertex(a, b, c);
      strength = b - 0.25 * (a - c) * offset;
    }
    std::optional<double> middle;
    if (options.position == EdgePosition::kHalfMaximumMiddle) {
      if (polarity == EdgePolarity::kBrightToDark && negated.empty())
        for (double g : gradient) negated.push_back(-g);
      middle = HalfMaximumMiddle(polarity == EdgePolarity::kBrightToDark ? negated : gradient,
                                 static_cast<int>(i));
    }
    SubpixelEdge edge;
    edge.position_px = middle ? *middle * profile.step_px
                              : (static_cast<double>(i) + offset) * profile.step_px;
    edge.point_px = profile.PointAt(edge.position_px);
    edge.polarity = polarity;
    edge.strength = strength;
    edges.push_back(edge);
  }
  return edges;
}

}  // namespace drogue
