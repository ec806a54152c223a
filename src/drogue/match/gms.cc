#include "drogue/match/gms.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "drogue/util/error.h"

namespace drogue {
namespace {

// The ring of eight neighbours of a cell in clockwise order, then the cell itself (place 8).
// Turning the 3x3 pattern by k * 45 degrees maps ring place p of image 1 onto ring place
// (p + k) % 8 of image 2; the center maps onto the center.
const std::array<cv::Point, 9> kPlaces = {
    {{-1, -1}, {0, -1}, {1, -1}, {1, 0}, {1, 1}, {0, 1}, {-1, 1}, {-1, 0}, {0, 0}}};
constexpr int kCenter = 8;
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
  int CellOf(const cv::Point2d& p) const {
    const int cx = static_cast<int>(std::floor(p.x * cells_per_px_x + shift_x));
    const int cy = static_cast<int>(std::floor(p.y * cells_per_px_y + shift_y));
    return std::clamp(cy, 0, rows - 1) * cols + std::clamp(cx, 0, cols - 1);
  }
  // The cell at `offset` from `cell`, or -1 outside the grid.
  int Neighbour(int cell, cv::Point offset) const {
    const int x = cell % cols + offset.x;
    const int y = cell / cols + offset.y;
    return (x < 0 || y < 0 || x >= cols || y >= rows) ? -1 : y * cols + x;
  }
  // The place (index into kPlaces) of cell `to` in the 3x3 neighbourhood of `from`, or -1.
  int PlaceOf(int from, int to) const {
    const int dx = to % cols - from % cols;
    const int dy = to / cols - from / cols;
    if (std::abs(dx) > 1 || std::abs(dy) > 1) return -1;
    static constexpr int kPlaceOfOffset[3][3] = {{0, 1, 2}, {7, 8, 3}, {6, 5, 4}};
    return kPlaceOfOffset[dy + 1][dx + 1];
  }
};

// One grid pair (a shift of grid 1, a scale of grid 2): marks in inliers[k] the matches it
// accepts under rotation k, for every rotation in [0, num_rotations). Instead of a table of
// counts per (cell 1, cell 2) pair, each match is credited to the score of the (at most 9)
// cells whose neighbourhood it supports, and to the one rotation under which it does: the
// same sums, in O(matches + cells) time and memory.
void RunGrid(const GmsOptions& options, const Grid& grid1, const Grid& grid2,
             const std::vector<PointMatch>& matches, int num_rotations,
             std::vector<std::vector<bool>>& inliers) {
  const int n1 = grid1.NumCells();
  const int n = static_cast<int>(matches.size());
  std::vector<int> cell1(n), cell2(n), count1(n1, 0);
  for (int i = 0; i < n; ++i) {
    cell1[i] = grid1.CellOf(matches[i].point1_px);
    cell2[i] = grid2.CellOf(matches[i].point2_px);
    ++count1[cell1[i]];
  }
  // The pair cell of each cell of image 1, where most of its matches go: the matches
  // bucketed by cell 1 (counting sort), then one vote count per bucket.
  std::vector<int> bucket_start(n1 + 1, 0);
  for (int c = 0; c < n1; ++c) bucket_start[c + 1] = bucket_start[c] + count1[c];
  std::vector<int> by_cell(n), fill(bucket_start.begin(), bucket_start.end() - 1);
  for (int i = 0; i < n; ++i) by_cell[fill[cell1[i]]++] = i;
  std::vector<int> pair(n1, -1), votes(grid2.NumCells(), 0);
  for (int c = 0; c < n1; ++c) {
    const auto begin = by_cell.begin() + bucket_start[c],
               end = by_cell.begin() + bucket_start[c + 1];
    for (auto i = begin; i != end; ++i) ++votes[cell2[*i]];
    int best = 0;  // ties go to the earliest match's cell
    for (auto i = begin; i != end; ++i) {
      if (votes[cell2[*i]] > best) {
        best = votes[cell2[*i]];
        pair[c] = cell2[*i];
      }
    }
    for (auto i = begin; i != end; ++i) votes[cell2[*i]] = 0;
  }
  // score[c * 8 + k]: matches from the 3x3 cells around c into the 3x3 cells around pair[c]
  // turned by k. Match (a, b) sits at place p around c = a - offset(p); it counts for the
  // rotation that takes p to b's place around pair[c].
  std::vector<int> score(static_cast<size_t>(n1) * kNumRotations, 0);
  for (int i = 0; i < n; ++i) {
    for (int p = 0; p < 9; ++p) {
      const int c = grid1.Neighbour(cell1[i], -kPlaces[p]);
      if (c < 0 || pair[c] < 0) continue;
      const int q = grid2.PlaceOf(pair[c], cell2[i]);
      if (q < 0 || (q == kCenter) != (p == kCenter)) continue;
      if (p == kCenter) {
        for (int k = 0; k < kNumRotations; ++k) ++score[c * kNumRotations + k];
      } else {
        ++score[c * kNumRotations + (q - p + kNumRotations) % kNumRotations];
      }
    }
  }
  std::vector<double> threshold(n1);
  for (int c = 0; c < n1; ++c) {
    int neighbourhood_count = 0;
    for (const cv::Point& offset : kPlaces) {
      const int a = grid1.Neighbour(c, offset);
      if (a >= 0) neighbourhood_count += count1[a];
    }
    threshold[c] = options.alpha * std::sqrt(neighbourhood_count / 9.0);
  }
  for (int k = 0; k < num_rotations; ++k) {
    for (int i = 0; i < n; ++i) {
      const int c = cell1[i];
      if (pair[c] == cell2[i] && score[c * kNumRotations + k] >= threshold[c]) {
        inliers[k][i] = true;
      }
    }
  }
}

}  // namespace

void GmsOptions::Check() const {
  CheckInput(grid_cols > 0, "GmsOptions.grid_cols must be > 0");
  CheckInput(grid_rows > 0, "GmsOptions.grid_rows must be > 0");
  CheckInput(alpha > 0, "GmsOptions.alpha must be > 0");
  CheckInput(min_inliers > 0, "GmsOptions.min_inliers must be > 0");
}

GmsResult FilterMatchesGms(const GmsOptions& options, cv::Size image_size1, cv::Size image_size2,
                           const std::vector<PointMatch>& matches) {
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
      options.with_scale
          ? std::vector<double>{1.0, 0.5, 1 / std::numbers::sqrt2, std::numbers::sqrt2, 2.0}
          : std::vector<double>{1.0};
  const std::array<cv::Point2d, 4> shifts = {{{0, 0}, {0.5, 0}, {0, 0.5}, {0.5, 0.5}}};
  for (double scale : scales) {
    const Grid grid2(image_size2,
                     std::max(1, static_cast<int>(std::lround(options.grid_cols * scale))),
                     std::max(1, static_cast<int>(std::lround(options.grid_rows * scale))), 0, 0);
    std::vector<std::vector<bool>> inliers(num_rotations, std::vector<bool>(matches.size(), false));
    for (const cv::Point2d& shift : shifts) {
      const Grid grid1(image_size1, options.grid_cols, options.grid_rows, shift.x, shift.y);
      RunGrid(options, grid1, grid2, matches, num_rotations, inliers);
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
