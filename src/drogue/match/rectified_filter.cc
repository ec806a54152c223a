#include "drogue/match/rectified_filter.h"

#include <cmath>

#include "drogue/match/row_zncc.h"
#include "drogue/util/error.h"

namespace drogue {
namespace {

// Bilinear samples of the 8-bit `image` on the grid of out's size centred at `center`
// (sample (x, y) at center + (x - cols/2, y - rows/2)). All samples share one fractional
// offset, so one set of weights serves. The grid and its right/lower neighbours must be
// inside the image (Inside()).
void SampleGrid(const cv::Mat& image, cv::Point2d center, cv::Mat_<float>& out) {
  const double x0 = center.x - out.cols / 2, y0 = center.y - out.rows / 2;
  const int ix = static_cast<int>(std::floor(x0)), iy = static_cast<int>(std::floor(y0));
  const float fx = static_cast<float>(x0 - ix), fy = static_cast<float>(y0 - iy);
  for (int y = 0; y < out.rows; ++y) {
    const uchar* top = image.ptr<uchar>(iy + y) + ix;
    const uchar* bottom = image.ptr<uchar>(iy + y + 1) + ix;
    float* row = out[y];
    for (int x = 0; x < out.cols; ++x) {
      row[x] = (1 - fy) * ((1 - fx) * top[x] + fx * top[x + 1]) +
               fy * ((1 - fx) * bottom[x] + fx * bottom[x + 1]);
    }
  }
}

// Makes `patch` zero-mean with unit norm; false when it is flat.
bool NormalisePatch(cv::Mat_<float>& patch) {
  double sum = 0, sum_sq = 0;
  for (float v : patch) sum += v;
  const float mean = static_cast<float>(sum / patch.total());
  for (float& v : patch) {
    v -= mean;
    sum_sq += v * v;
  }
  if (sum_sq < 1e-6) return false;
  const float scale = static_cast<float>(1 / std::sqrt(sum_sq));
  for (float& v : patch) v *= scale;
  return true;
}

// ZNCC of a normalised patch with the window of `strip` starting at column `x0`; the zero
// mean of `normalised` makes sum(a * b) equal to sum(a * (b - mean(b))). -1 when b is flat.
double Zncc(const cv::Mat_<float>& normalised, const cv::Mat_<float>& strip, int x0) {
  double dot = 0, sum = 0, sum_sq = 0;
  for (int y = 0; y < normalised.rows; ++y) {
    const float* pa = normalised[y];
    const float* pb = strip[y] + x0;
    for (int x = 0; x < normalised.cols; ++x) {
      dot += pa[x] * pb[x];
      sum += pb[x];
      sum_sq += pb[x] * pb[x];
    }
  }
  const double centred_sq = sum_sq - sum * sum / static_cast<double>(normalised.total());
  return centred_sq > 1e-6 ? dot / std::sqrt(centred_sq) : -1.0;
}

bool Inside(cv::Point2d center, int half_width, int half_height, cv::Size size) {
  // Bilinear sampling at a fractional position reads one more pixel to the right and down.
  return center.x - half_width >= 0 && center.y - half_height >= 0 &&
         center.x + half_width < size.width - 1 && center.y + half_height < size.height - 1;
}

}  // namespace

void RectifiedFilterOptions::Check() const {
  CheckInput(max_row_difference_px >= 0,
             "RectifiedFilterOptions.max_row_difference_px must be >= 0");
  CheckInput(min_disparity_px >= 0, "RectifiedFilterOptions.min_disparity_px must be >= 0");
  CheckInput(max_disparity_px >= min_disparity_px,
             "RectifiedFilterOptions.max_disparity_px must be >= min_disparity_px");
  CheckInput(patch_radius_px >= 1, "RectifiedFilterOptions.patch_radius_px must be >= 1");
  CheckInput(search_radius_px >= 1, "RectifiedFilterOptions.search_radius_px must be >= 1");
  CheckInput(min_zncc >= -1 && min_zncc <= 1, "RectifiedFilterOptions.min_zncc must be in [-1, 1]");
  CheckInput(min_matches > 0, "RectifiedFilterOptions.min_matches must be > 0");
}

RectifiedFilterResult FilterRectifiedMatches(const RectifiedFilterOptions& options,
                                             const cv::Mat& left, const cv::Mat& right,
                                             const std::vector<PointMatch>& matches) {
  options.Check();
  CheckInput(!left.empty() && left.type() == CV_8UC1,
             "FilterRectifiedMatches: left image must be non-empty 8-bit gray");
  CheckInput(!right.empty() && right.type() == CV_8UC1,
             "FilterRectifiedMatches: right image must be non-empty 8-bit gray");
  CheckInput(left.size() == right.size(),
             "FilterRectifiedMatches: left and right images differ in size");
  RectifiedFilterResult result;
  result.num_input = static_cast<int>(matches.size());

  std::vector<PointMatch> in_range;
  for (const PointMatch& m : matches) {
    if (std::abs(m.point1_px.y - m.point2_px.y) > options.max_row_difference_px) continue;
    ++result.num_row_consistent;
    const double d = m.point1_px.x - m.point2_px.x;
    if (d <= 0 || d < options.min_disparity_px || d > options.max_disparity_px) continue;
    in_range.push_back(m);
  }
  result.num_disparity_in_range = static_cast<int>(in_range.size());

  const int r = options.patch_radius_px;
  const int s = options.search_radius_px;
  // The right strip holds every candidate patch: step k is the patch centred at column
  // r + s - k of the strip (disparity round(d) + k).
  cv::Mat_<float> left_patch(2 * r + 1, 2 * r + 1), strip(2 * r + 1, 2 * (r + s) + 1);
  std::vector<double> zncc(2 * s + 1);
  for (const PointMatch& m : in_range) {
    const double d = m.point1_px.x - m.point2_px.x;
    if (!options.refine) {
      result.matches.push_back(m);
      result.disparity_px.push_back(d);
      continue;
    }
    const double d0 = std::round(d);
    const cv::Point2d center2(m.point1_px.x - d0, m.point1_px.y);
    if (!Inside(m.point1_px, r, r, left.size()) || !Inside(center2, r + s, r, right.size())) {
      continue;
    }
    SampleGrid(left, m.point1_px, left_patch);
    if (!NormalisePatch(left_patch)) continue;
    SampleGrid(right, center2, strip);
    for (int k = -s; k <= s; ++k) zncc[k + s] = Zncc(left_patch, strip, s - k);
    const ZnccPeak peak = FindZnccPeak(zncc);
    if (!peak.bracketed || peak.zncc < options.min_zncc) continue;
    const double refined = d0 + (peak.index - s) + peak.offset;
    result.matches.push_back({m.point1_px, {m.point1_px.x - refined, m.point1_px.y}});
    result.disparity_px.push_back(refined);
  }
  result.num_refined = static_cast<int>(result.matches.size());
  result.success = result.num_refined >= options.min_matches;
  result.message = result.success ? "ok" : "too few matches after the epipolar filter";
  return result;
}

}  // namespace drogue
