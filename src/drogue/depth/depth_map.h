// Depth of the drogue ROI from stereo matches (paper section 2.2, Fig. 1 and Fig. 3):
// each rectified match is triangulated into a 3D point in the left camera frame (mm), the
// points are gated to the drogue's depth, and their depths Z are rasterized into a depth map
// over the left ROI, 0 where there is no point.
//
// Depth-map cell (i, j) covers the rectified left pixels x in [x0 + j*g, x0 + (j+1)*g),
// y in [y0 + i*g, y0 + (i+1)*g), where (x0, y0) is the ROI's upper-left pixel and g the grid
// factor (the paper's map is at half resolution, g = 2, which is the "x 2" of its eq. 2).
//
// The same points are also rasterized at their right-image positions into a right depth map
// of the same size, over the left ROI's window shifted left by the points' median disparity
// (rounded to a pixel): the drogue's region of the right image, so that a method can run on
// both images and triangulate what it finds (the paper's 3D point).
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "drogue/camera/rectification.h"

namespace drogue {

// One correspondence in rectified pixels (left and right rows agree).
struct RectifiedMatch {
  cv::Point2d left_px;
  cv::Point2d right_px;
};

struct StereoPoint {
  cv::Point2d left_rectified_px;
  cv::Point2d right_rectified_px;
  double disparity_px = 0;  // left x - right x
  cv::Point3d point_in_left_mm;
};

struct DepthMapOptions {
  int grid_factor = 2;      // rectified px per depth-map cell (the paper's eq. 2 factor)
  double gate_mm = 150;     // half-width of the depth window kept around the drogue, mm
  int min_points = 20;      // fewer gated points than this is a failure

  void Check() const;
};

struct DepthMapResult {
  bool success = false;
  std::string message;
  std::vector<StereoPoint> points;  // the gated points inside the segmentation mask
  cv::Mat depth_mm;                 // CV_64FC1, cells, 0 = no point
  cv::Point origin_px;              // rectified left pixel of cell (0, 0)'s corner
  cv::Mat right_depth_mm;           // CV_64FC1, depth_mm's size: the points at their right
                                    // positions (those outside its window are left out)
  cv::Point right_origin_px;        // rectified right pixel of its cell (0, 0)'s corner
  int grid_factor = 2;
  double drogue_depth_mm = 0;       // center of the kept depth window, mm
  int num_matches = 0;              // input
  int num_outside_mask = 0;         // dropped by the segmentation
  int num_outside_gate = 0;         // dropped by the depth gate (background, mismatches)
};

// `left_roi_rect_px` is the left ROI in rectified pixels, `mask` (its size, CV_8UC1, 255 =
// keep; empty = keep all) the segmentation. The depth window is the one of width
// 2 * gate_mm that holds the most points, which is the drogue when the ROI is around it.
DepthMapResult BuildDepthMap(const DepthMapOptions& options, const Rectification& rect,
                             const cv::Rect& left_roi_rect_px, const cv::Mat& mask,
                             const std::vector<RectifiedMatch>& matches);

}  // namespace drogue
