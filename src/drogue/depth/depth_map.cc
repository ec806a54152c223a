#include "drogue/depth/depth_map.h"

#include <algorithm>
#include <cmath>

#include "drogue/util/error.h"

namespace drogue {

void DepthMapOptions::Check() const {
  CheckInput(grid_factor >= 1, "depth: grid_factor must be at least 1");
  CheckInput(gate_mm > 0, "depth: gate_mm must be positive");
  CheckInput(min_points >= 1, "depth: min_points must be at least 1");
}

DepthMapResult BuildDepthMap(const DepthMapOptions& options, const Rectification& rect,
                             const cv::Rect& left_roi_rect_px, const cv::Mat& mask,
                             const std::vector<RectifiedMatch>& matches) {
  options.Check();
  DepthMapResult result;
  result.grid_factor = options.grid_factor;
  result.origin_px = left_roi_rect_px.tl();
  result.num_matches = static_cast<int>(matches.size());
  const int g = options.grid_factor;
  result.depth_mm = cv::Mat::zeros((left_roi_rect_px.height + g - 1) / g,
                                   (left_roi_rect_px.width + g - 1) / g, CV_64FC1);
  std::vector<StereoPoint> candidates;
  for (const RectifiedMatch& m : matches) {
    const double disparity = m.left_px.x - m.right_px.x;
    const cv::Point local(static_cast<int>(std::lround(m.left_px.x)) - left_roi_rect_px.x,
                          static_cast<int>(std::lround(m.left_px.y)) - left_roi_rect_px.y);
    if (disparity <= 0 || local.x < 0 || local.y < 0 || local.x >= left_roi_rect_px.width ||
        local.y >= left_roi_rect_px.height) {
      ++result.num_outside_gate;
      continue;
    }
    if (!mask.empty() && mask.at<uchar>(local) == 0) {
      ++result.num_outside_mask;
      continue;
    }
    candidates.push_back({m.left_px, disparity, TriangulateRectified(rect, m.left_px, disparity)});
  }
  // The densest depth window of width 2 * gate: two pointers over the sorted depths.
  std::vector<double> depths;
  for (const StereoPoint& p : candidates) depths.push_back(p.point_in_left_mm.z);
  std::sort(depths.begin(), depths.end());
  std::size_t best_begin = 0, best_count = 0;
  for (std::size_t begin = 0, end = 0; begin < depths.size(); ++begin) {
    while (end < depths.size() && depths[end] <= depths[begin] + 2 * options.gate_mm) ++end;
    if (end - begin > best_count) {
      best_count = end - begin;
      best_begin = begin;
    }
  }
  if (best_count < static_cast<std::size_t>(options.min_points)) {
    result.num_outside_gate += static_cast<int>(candidates.size());
    result.message = "too few matched points on the drogue (" + std::to_string(best_count) + ")";
    return result;
  }
  const double z_low = depths[best_begin];
  const double z_high = z_low + 2 * options.gate_mm;
  result.drogue_depth_mm = z_low + options.gate_mm;
  cv::Mat counts = cv::Mat::zeros(result.depth_mm.size(), CV_32SC1);
  for (const StereoPoint& p : candidates) {
    if (p.point_in_left_mm.z < z_low || p.point_in_left_mm.z > z_high) {
      ++result.num_outside_gate;
      continue;
    }
    result.points.push_back(p);
    const int col = (static_cast<int>(std::lround(p.left_rectified_px.x)) - left_roi_rect_px.x) / g;
    const int row = (static_cast<int>(std::lround(p.left_rectified_px.y)) - left_roi_rect_px.y) / g;
    result.depth_mm.at<double>(row, col) += p.point_in_left_mm.z;
    ++counts.at<int>(row, col);
  }
  for (int r = 0; r < counts.rows; ++r) {
    for (int c = 0; c < counts.cols; ++c) {
      if (counts.at<int>(r, c) > 0) result.depth_mm.at<double>(r, c) /= counts.at<int>(r, c);
    }
  }
  result.success = true;
  return result;
}

}  // namespace drogue
