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

}  // namespace drogue
