#include "drogue/match/row_zncc.h"

#include <algorithm>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "drogue/util/error.h"

namespace drogue {

ZnccPeak FindZnccPeak(std::span<const double> scores) {
  CheckInput(!scores.empty(), "FindZnccPeak: no scores");
  ZnccPeak peak;
  peak.index = static_cast<int>(std::max_element(scores.begin(), scores.end()) - scores.begin());
  peak.zncc = scores[peak.index];
  peak.bracketed = peak.index > 0 && peak.index + 1 < static_cast<int>(scores.size());
  if (peak.bracketed) {
    const double a = scores[peak.index - 1], b = peak.zncc, c = scores[peak.index + 1];
    const double curvature = a - 2 * b + c;
    if (curvature < 0) peak.offset = 0.5 * (a - c) / curvature;
  }
  return peak;
}

std::optional<RowMatch> MatchAlongRows(const cv::Mat& patch, const cv::Mat& search, int first_px,
                                       int last_px) {
  const int half = patch.cols / 2;
  first_px = std::max(first_px, half);
  last_px = std::min(last_px, search.cols - 1 - (patch.cols - 1 - half));
  if (last_px < first_px || search.rows != patch.rows) return std::nullopt;
  cv::Mat scores;
  cv::matchTemplate(search.colRange(first_px - half, last_px - half + patch.cols), patch, scores,
                    cv::TM_CCOEFF_NORMED);
  const std::vector<double> row(scores.begin<float>(), scores.end<float>());
  const ZnccPeak peak = FindZnccPeak(row);
  return RowMatch{first_px + peak.index + peak.offset, peak.zncc};
}

DenseRowMatches MatchRowsDense(const cv::Mat& image, const cv::Mat& other, cv::Rect region,
                               int column_offset_px, int disparity_sign, int d_min, int d_max,
                               int half) {
  CheckInput(half >= 1 && d_max >= d_min && image.rows == other.rows &&
                 image.type() == other.type() && image.channels() == 1,
             "MatchRowsDense: bad images or ranges");
  DenseRowMatches result{cv::Mat(region.size(), CV_64F, cv::Scalar(0)),
                         cv::Mat(region.size(), CV_64F, cv::Scalar(-1))};
  // The region with a margin of `half`, where every patch fits in `image`.
  const cv::Rect padded(region.x - half, region.y - half, region.width + 2 * half,
                        region.height + 2 * half);
  if (region.empty() || (padded & cv::Rect(0, 0, image.cols, image.rows)) != padded) return result;
  cv::Mat a, a_mean, a_var;
  image(padded).convertTo(a, CV_32F);
  const cv::Size box(2 * half + 1, 2 * half + 1);
  cv::boxFilter(a, a_mean, CV_32F, box);
  cv::boxFilter(a.mul(a), a_var, CV_32F, box);
  a_var -= a_mean.mul(a_mean);
  // The rows of `other` the patches use, widened so that every shifted window exists
  // (outside: no contrast, no match).
  const int reach = std::max(std::abs(d_min), std::abs(d_max)) + std::abs(column_offset_px) + padded.width;
  cv::Mat wide;
  other.rowRange(padded.y, padded.y + padded.height).convertTo(wide, CV_32F);
  cv::copyMakeBorder(wide, wide, 0, 0, reach, reach, cv::BORDER_CONSTANT, cv::Scalar(0));
  const cv::Rect inner(half, half, region.width, region.height);
  std::vector<cv::Mat> scores;
  for (int d = d_min; d <= d_max; ++d) {
    const int x0 = padded.x + column_offset_px - disparity_sign * d + reach;
    const cv::Mat b = wide(cv::Rect(x0, 0, padded.width, padded.height));
    cv::Mat b_mean, b_var, ab;
    cv::boxFilter(b, b_mean, CV_32F, box);
    cv::boxFilter(b.mul(b), b_var, CV_32F, box);
    b_var -= b_mean.mul(b_mean);
    cv::boxFilter(a.mul(b), ab, CV_32F, box);
    ab -= a_mean.mul(b_mean);
    cv::Mat denominator;
    cv::sqrt(cv::max(a_var.mul(b_var), 0), denominator);
    cv::Mat z = ab / cv::max(denominator, 1e-3f);
    z.setTo(-1, denominator < 1e-3f);
    scores.push_back(z(inner).clone());
  }
  std::vector<double> column(scores.size());
  for (int i = 0; i < region.height; ++i) {
    for (int j = 0; j < region.width; ++j) {
      for (std::size_t k = 0; k < scores.size(); ++k) column[k] = scores[k].at<float>(i, j);
      const ZnccPeak peak = FindZnccPeak(column);
      if (!peak.bracketed || peak.zncc <= -1) continue;
      result.disparity_px.at<double>(i, j) = d_min + peak.index + peak.offset;
      result.zncc.at<double>(i, j) = peak.zncc;
    }
  }
  return result;
}

}  // namespace drogue
