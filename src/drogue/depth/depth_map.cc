#include "drogue/depth/depth_map.h"

#include <algorithm>
#include <cmath>

#include "drogue/util/error.h"

namespace drogue {
namespace {

// The mean depth of the points in each cell of a map of `cells` whose cell (0, 0) has its
// corner at `origin_px`, at their left or right positions; points outside are left out.
cv::Mat RasterizeDepths(const std::vector<StereoPoint>& points, Camera camera,
                        cv::Point origin_px, cv::Size cells, int grid_factor) {
  cv::Mat depth_mm = cv::Mat::zeros(cells, CV_64FC1);
  cv::Mat counts = cv::Mat::zeros(cells, CV_32SC1);
  for (const StereoPoint& p : points) {
    const cv::Point2d& q = camera == Camera::kLeft ? p.left_rectified_px : p.right_rectified_px;
    const int x = static_cast<int>(std::lround(q.x)) - origin_px.x;
    const int y = static_cast<int>(std::lround(q.y)) - origin_px.y;
    if (x < 0 || y < 0 || x >= cells.width * grid_factor || y >= cells.height * grid_factor)
      continue;
    depth_mm.at<double>(y / grid_factor, x / grid_factor) += p.point_in_left_mm.z;
    ++counts.at<int>(y / grid_factor, x / grid_factor);
  }
  for (int r = 0; r < counts.rows; ++r) {
    for (int c = 0; c < counts.cols; ++c) {
      if (counts.at<int>(r, c) > 0) depth_mm.at<double>(r, c) /= counts.at<int>(r, c);
    }
  }
  return depth_mm;
}

}  // namespace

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
  const cv::Size cells((left_roi_rect_px.width + g - 1) / g, (left_roi_rect_px.height + g - 1) / g);
  result.depth_mm = cv::Mat::zeros(cells, CV_64FC1);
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
    candidates.push_back(
        {m.left_px, m.right_px, disparity, TriangulateRectified(rect, m.left_px, disparity)});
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
  std::vector<double> disparities;
  for (const StereoPoint& p : candidates) {
    if (p.point_in_left_mm.z < z_low || p.point_in_left_mm.z > z_high) {
      ++result.num_outside_gate;
      continue;
    }
    result.points.push_back(p);
    disparities.push_back(p.disparity_px);
  }
  result.depth_mm = RasterizeDepths(result.points, Camera::kLeft, result.origin_px, cells, g);
  std::nth_element(disparities.begin(), disparities.begin() + disparities.size() / 2,
                   disparities.end());
  result.right_origin_px =
      result.origin_px - cv::Point(static_cast<int>(std::lround(disparities[disparities.size() / 2])), 0);
  result.right_depth_mm =
      RasterizeDepths(result.points, Camera::kRight, result.right_origin_px, cells, g);
  result.success = true;
  return result;
}

}  // namespace drogue
