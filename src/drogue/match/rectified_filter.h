// The epipolar filter and sub-pixel disparity of matches between the two images of a
// rectified stereo pair (rows of the left and the right image are epipolar lines).
//
// A match (x1, y1) <-> (x2, y2) is kept when its rows agree, |y1 - y2| <= max_row_difference,
// and its disparity d = x1 - x2 is positive and within [min_disparity, max_disparity].
// Then d is refined along the row: a (2r+1)^2 patch around the left point (bilinear, at its
// sub-pixel position) is compared by zero-mean normalised cross-correlation (ZNCC) with
// right patches at the same row and integer steps of disparity round(d) + k,
// |k| <= search_radius; the parabola through the best ZNCC and its two neighbours gives the
// sub-pixel disparity (FindZnccPeak, row_zncc.h). The refined match is (x1, y1) <-> (x1 - d, y1). A match is dropped
// when its best ZNCC is below min_zncc, the best step is at the end of the search range (no
// bracketed peak), or a patch leaves an image.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "drogue/match/point_match.h"

namespace drogue {

struct RectifiedFilterOptions {
  double max_row_difference_px = 1.0;  // largest |y1 - y2|, px
  double min_disparity_px = 0.0;       // smallest disparity x1 - x2 (and always > 0), px
  double max_disparity_px = 1000.0;    // largest disparity x1 - x2, px
  bool refine = true;                  // sub-pixel disparity by ZNCC along the row
  int patch_radius_px = 4;             // ZNCC patch is (2r+1) x (2r+1), px
  int search_radius_px = 3;            // integer disparity steps tried each side, px
  double min_zncc = 0.8;               // smallest accepted best ZNCC, in [-1, 1]
  int min_matches = 8;                 // fewest surviving matches for success, count

  // Throws InputError naming the field of any value out of range.
  void Check() const;
};

struct RectifiedFilterResult {
  bool success = false;
  std::string message;
  std::vector<PointMatch> matches;   // survivors, x2 sub-pixel when refined
  std::vector<double> disparity_px;  // x1 - x2 of each survivor
  int num_input = 0;
  int num_row_consistent = 0;      // after the row test
  int num_disparity_in_range = 0;  // after the disparity test
  int num_refined = 0;             // after the refinement (= previous when refine is off)
};

// Filters and refines matches between the rectified images `left` and `right` (8-bit gray,
// the images the match coordinates refer to). Throws InputError when the images are empty,
// not 8-bit single-channel, or of different sizes.
RectifiedFilterResult FilterRectifiedMatches(const RectifiedFilterOptions& options,
                                             const cv::Mat& left, const cv::Mat& right,
                                             const std::vector<PointMatch>& matches);

}  // namespace drogue
