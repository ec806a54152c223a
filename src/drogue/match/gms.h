// Grid-based Motion Statistics (GMS; Bian et al., "GMS: Grid-based Motion Statistics for
// Fast, Ultra-robust Feature Correspondence", CVPR 2017): the match filter of the paper's
// section 2.2 ("a grid of nine squares, the center point is the matching point to be
// judged, the grid pattern is rotated in eight directions with theta = 45 degrees, and the
// best matching point is selected by the maximum value of the numerical distribution").
//
// Both images are cut into a grid (grid_cols x grid_rows cells over the image, whatever its
// size). Each match votes for its (cell in image 1, cell in image 2) pair. For every cell i
// of image 1 the pair cell j of image 2 is the one most of i's matches go to. The score of
// (i, j) is the number of matches from the 3x3 cells around i into the corresponding 3x3
// cells around j; for a true pair it is large because true matches move smoothly, for a
// false one it is the count of chance coincidences. (i, j) is accepted when
//   score >= alpha * sqrt(n),  n = (number of matches in the 3x3 cells around i) / 9,
// and a match is an inlier when it goes from i to j of an accepted pair. The whole test is
// repeated with the grid of image 1 shifted by half a cell in x, in y and in both, and a
// match is kept when any of the four grids accepts it (a match near a cell border has
// support on both sides). Rotation: the 3x3 neighbourhood of image 2 is also read turned by
// k * 45 degrees (its ring of eight cells shifted by k places), k = 0..7; scale: the grid of
// image 2 is also tried with 1/2, 1/sqrt(2), sqrt(2), 2 times as many cells per side. Among
// rotations and scales the one with most inliers wins (one global motion, as in GMS).
// Cost: O(matches + cells) per grid, cell counts in flat arrays.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "drogue/match/point_match.h"

namespace drogue {

struct GmsOptions {
  int grid_cols = 20;         // cells across each image, count
  int grid_rows = 20;         // cells down each image, count
  double alpha = 6.0;         // threshold factor of alpha * sqrt(n), dimensionless
  bool with_rotation = true;  // also try the 3x3 pattern turned by k * 45 degrees
  bool with_scale = false;    // also try image-2 grids at scales 1/2 .. 2
  int min_inliers = 1;        // fewest inliers for success, count

  // Throws InputError naming the field: non-positive grid or min_inliers, alpha <= 0.
  void Check() const;
};

struct GmsResult {
  bool success = false;
  std::string message;
  std::vector<bool> is_inlier;  // one per input match
  int num_inliers = 0;
  int rotation_steps = 0;  // winning rotation k (pattern turned by k * 45 degrees)
  double scale = 1.0;      // winning image-2 grid scale
};

// Runs GMS on matches between an image of size `image_size1` and one of `image_size2`.
// Fails (success = false) when there are no matches or fewer than min_inliers survive.
GmsResult FilterMatchesGms(const GmsOptions& options, cv::Size image_size1, cv::Size image_size2,
                           const std::vector<PointMatch>& matches);

}  // namespace drogue
