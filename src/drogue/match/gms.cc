#include "drogue/match/gms.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "drogue/util/error.h"

namespace drogue {
namespace {

// The ring of eight neighbours of a cell in clockwise order; turning the 3x3 pattern by
// k * 45 degrees maps ring place p of image 1 onto ring place (p + k) % 8 of image 2.
const std::array<cv::Point, 8> kRing = {{{-1, -1}, {0, -1}, {1, -1}, {1, 0},
                                             {1, 1},   {0, 1},  {-1, 1}, {-1, 0}}};
constexpr int kNumRotations = 8;

struct Grid {
  int cols;
  int rows;
  double shift_x;  // cells
  double shift_y;  // cells
  double cells_per_px_x;
  double cells_per_px_y;

  Grid(cv::Size image_size, int base_cols, int base_rows, double shift_x_cells,
       double shift_y_cells)
      : cols(base_cols + (shift_x_cells > 0 ? 1 : 0)),
        rows(base_rows + (shift_y_cells > 0 ? 1 : 0)),
        shift_x(shift_x_cells),
        shift_y(shift_y_cells),
        cells_per_px_x(static_cast<double>(base_cols) / image_size.width),
        cells_per_px_y(static_cast<double>(base_rows) / image_size.height) {}

  int NumCells() const { return cols * rows; }
  cv::Point CellOf(const cv::Point2d& p) const {
    const int cx = static_cast<int>(std::floor(p.x * cells_per_px_x + shift_x));
    const int cy = static_cast<int>(std::floor(p.y * cells_per_px_y + shift_y));
    return {std::clamp(cx, 0, cols - 1), std::clamp(cy, 0, rows - 1)};
  }
  int Index(cv::Point c) const { return c.y * cols + c.x; }
  // Index of the cell at `offset` from `cell`, or -1 outside the grid.
  int Neighbour(int cell, cv::Point offset) const {
    const int x = cell % cols + offset.x;
    const int y = cell / cols + offset.y;
    return (x < 0 || y < 0 || x >= cols || y >= rows) ? -1 : y * cols + x;
  }
};

// One grid pair (a shift of grid 1, a scale of grid 2): marks in inliers[k] the matches it
// accepts under rotation k, for every rotation in [0, num_rotations).
void RunGrid(const GmsOptions& options, const Grid& grid1, const Grid& grid2,
             const std::vector<PointMatch>& matches, int num_rotations,
             std::vector<int>& motion, std::vector<std::vector<bool>>& inliers) {
  const int n1 = grid1.NumCells();
  const int n2 = grid2.NumCells();
  // `motion` is all zeros on entry and on exit: only the entries matches touch are reset,
  // so a grid costs O(matches + cells), not O(cells^2).
  if (motion.size() < static_cast<size_t>(n1) * n2) motion.resize(static_cast<size_t>(n1) * n2, 0);
  std::vector<int> cell1(matches.size()), cell2(matches.size());
  std::vector<int> count1(n1, 0);
  for (size_t i = 0; i < matches.size(); ++i) {
    cell1[i] = grid1.Index(grid1.CellOf(matches[i].point1_px));
    cell2[i] = grid2.Index(grid2.CellOf(matches[i].point2_px));
    ++count1[cell1[i]];
    ++motion[static_cast<size_t>(cell1[i]) * n2 + cell2[i]];
  }
  // The pair cell of each cell of image 1: where most of its matches go (O(matches)).
  std::vector<int> pair(n1, -1), pair_votes(n1, 0);
  for (size_t i = 0; i < matches.size(); ++i) {
    const int votes = motion[static_cast<size_t>(cell1[i]) * n2 + cell2[i]];
    if (votes > pair_votes[cell1[i]]) {
      pair_votes[cell1[i]] = votes;
      pair[cell1[i]] = cell2[i];
    }
  }
  std::vector<bool> accepted(n1);
  for (int k = 0; k < num_rotations; ++k) {
    for (int c = 0; c < n1; ++c) {
      accepted[c] = false;
      if (pair[c] < 0) continue;
      int score = pair_votes[c];
      int neighbourhood_count = count1[c];
      for (int p = 0; p < 8; ++p) {
        const int a = grid1.Neighbour(c, kRing[p]);
        if (a < 0) continue;
        neighbourhood_count += count1[a];
        const int b = grid2.Neighbour(pair[c], kRing[(p + k) % 8]);
        if (b >= 0) score += motion[static_cast<size_t>(a) * n2 + b];
      }
      accepted[c] = score >= options.alpha * std::sqrt(neighbourhood_count / 9.0);
    }
    for (size_t i = 0; i < matches.size(); ++i) {
      if (accepted[cell1[i]] && pair[cell1[i]] == cell2[i]) inliers[k][i] = true;
    }
  }
  for (size_t i = 0; i < matches.size(); ++i) motion[static_cast<size_t>(cell1[i]) * n2 + cell2[i]] = 0;
}

}  // namespace

void GmsOptions::Check() const {
  CheckInput(grid_cols > 0, "GmsOptions.grid_cols must be > 0");
  CheckInput(grid_rows > 0, "GmsOptions.grid_rows must be > 0");
  CheckInput(alpha > 0, "GmsOptions.alpha must be > 0");
  CheckInput(min_inliers > 0, "GmsOptions.min_inliers must be > 0");
}

GmsResult FilterMatchesGms(const GmsOptions& options, cv::Size image_size1,
                           cv::Size image_size2, const std::vector<PointMatch>& matches) {
  options.Check();
  CheckInput(image_size1.area() > 0 && image_size2.area() > 0,
             "FilterMatchesGms: image sizes must be positive");
  GmsResult result;
  result.is_inlier.assign(matches.size(), false);
  if (matches.empty()) {
    result.message = "no matches";
    return result;
  }
  const int num_rotations = options.with_rotation ? kNumRotations : 1;
  const std::vector<double> scales =
      options.with_scale ? std::vector<double>{1.0, 0.5, 1 / std::numbers::sqrt2, std::numbers::sqrt2, 2.0}
                         : std::vector<double>{1.0};
  const std::array<cv::Point2d, 4> shifts = {{{0, 0}, {0.5, 0}, {0, 0.5}, {0.5, 0.5}}};
  std::vector<int> motion;
  for (double scale : scales) {
    const Grid grid2(image_size2, std::max(1, static_cast<int>(std::lround(options.grid_cols * scale))),
                     std::max(1, static_cast<int>(std::lround(options.grid_rows * scale))), 0, 0);
    std::vector<std::vector<bool>> inliers(num_rotations,
                                           std::vector<bool>(matches.size(), false));
    for (const cv::Point2d& shift : shifts) {
      const Grid grid1(image_size1, options.grid_cols, options.grid_rows, shift.x, shift.y);
      RunGrid(options, grid1, grid2, matches, num_rotations, motion, inliers);
    }
    for (int k = 0; k < num_rotations; ++k) {
      const int count = static_cast<int>(std::count(inliers[k].begin(), inliers[k].end(), true));
      if (count > result.num_inliers) {
        result.num_inliers = count;
        result.is_inlier = inliers[k];
        result.rotation_steps = k;
        result.scale = scale;
      }
    }
  }
  result.success = result.num_inliers >= options.min_inliers;
  result.message = result.success ? "ok" : "too few GMS inliers";
  return result;
}

}  // namespace drogue
