// The ROI pair of the paper (section 2.1, first level of 3.2): the region of the drogue in
// the left image and the region of the right image that must contain it, both rectified.
//
// The left ROI is the rectified bounding box of the (compensated) box in the raw left
// image. The right ROI covers the same rows and the columns the left ROI can reach through
// the epipolar geometry for depths in [min_depth_mm, max_depth_mm]: x_right = x_left - d,
// with d = f * B / Z. Only the two ROIs are remapped, never the whole frames.
#pragma once

#include <string>

#include <opencv2/core.hpp>

#include "drogue/camera/rectification.h"

namespace drogue {

struct RoiPairOptions {
  double min_depth_mm = 1000;  // nearest drogue depth the right ROI must cover, mm
  double max_depth_mm = 4000;  // farthest drogue depth the right ROI must cover, mm
  int margin_px = 2;           // extra rows and columns around both ROIs, px
  int min_size_px = 16;        // a box smaller than this (either side) is refused, px

  void Check() const;
};

struct RoiPair {
  bool success = false;
  std::string message;
  cv::Rect left_roi_rect_px;   // in rectified left pixels
  cv::Rect right_roi_rect_px;  // in rectified right pixels: the same rows as the left ROI,
                               // columns clipped to the image
  cv::Mat left;                // rectified gray ROI images, CV_8UC1
  cv::Mat right;
  double min_disparity_px = 0;  // disparity range of the depth range
  double max_disparity_px = 0;
};

// The rectification maps of both whole images (for each rectified pixel its raw pixel, in
// cv::convertMaps' fixed-point form: CV_16SC2 and CV_16UC1), computed once per rig, so that
// per frame the ROIs are only remapped (about 34 MB for 1936x1456 images).
struct RectificationMaps {
  cv::Mat left_xy, left_fraction;
  cv::Mat right_xy, right_fraction;
};
RectificationMaps ComputeRectificationMaps(const StereoRig& rig, const Rectification& rect);

// Builds the rectified ROI pair for `box_raw_px` (raw left pixels). Fails (success = false)
// when the box is smaller than min_size_px or when the right ROI falls outside the right
// image. The images must be 8-bit gray of the rig's size (checked by the caller). With
// `maps`, an ROI inside the rectified frame is remapped through them (the same pixels as
// RemapRectifiedRoi up to the maps' 1/32 px interpolation steps, which it uses too);
// otherwise its map is computed (RemapRectifiedRoi).
RoiPair MakeRoiPair(const RoiPairOptions& options, const StereoRig& rig,
                    const Rectification& rect, const cv::Mat& left_raw, const cv::Mat& right_raw,
                    const cv::Rect2d& box_raw_px, const RectificationMaps* maps = nullptr);

}  // namespace drogue
