// Matching along the rows of a rectified pair (rows are epipolar lines) by zero-mean
// normalised cross-correlation (ZNCC, in [-1, 1]) with a sub-pixel peak.
//
// The scores are taken at integer steps along a row; the sub-pixel peak is the vertex of the
// parabola through the best score b and its neighbours a (before) and c (after):
// offset = (a - c) / (2 (a - 2b + c)) steps, in (-0.5, 0.5). A best score at either end of the
// scores (not bracketed), or three scores that are not concave, get no offset.
#pragma once

#include <optional>
#include <span>

#include <opencv2/core.hpp>

namespace drogue {

struct ZnccPeak {
  int index = 0;           // of the best score (the first of equal ones)
  double offset = 0;       // of the parabola's vertex from index, steps
  double zncc = 0;         // the best score
  bool bracketed = false;  // whether index has a score on both sides
};

// The peak of `scores` (ZNCC at consecutive integer steps). Throws InputError when empty.
ZnccPeak FindZnccPeak(std::span<const double> scores);

struct RowMatch {
  double column_px = 0;  // column of `search` (template centers), sub-pixel
  double zncc = 0;       // at the best integer column
};

// Where the center column (patch.cols / 2) of `patch` matches best along the rows of `search`
// (as many rows as `patch`, the same type, 8-bit or float gray), trying template centers from
// column first_px to last_px: cv::matchTemplate (TM_CCOEFF_NORMED) and FindZnccPeak. nullopt
// when the range, clipped to where the patch fits, is empty or the row counts differ.
std::optional<RowMatch> MatchAlongRows(const cv::Mat& patch, const cv::Mat& search, int first_px,
                                       int last_px);

// Dense matching along rows: for every pixel (x, y) of `region` (in `image`'s pixels), the
// (2 half + 1)^2 patch around it against the patches of `other` around (x + column_offset_px
// - disparity_sign * d, y) for the integer disparities d = d_min .. d_max (the same rows;
// columns outside `other` count as unmatched), ZNCC by box filters and the sub-pixel peak of
// FindZnccPeak. Per pixel of the region (CV_64F): the disparity, and the peak's ZNCC, -1 where
// the peak is not bracketed or a patch has no contrast (or leaves `image`).
struct DenseRowMatches {
  cv::Mat disparity_px;
  cv::Mat zncc;
};
DenseRowMatches MatchRowsDense(const cv::Mat& image, const cv::Mat& other, cv::Rect region,
                               int column_offset_px, int disparity_sign, int d_min, int d_max,
                               int half);

}  // namespace drogue
