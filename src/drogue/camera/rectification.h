// Stereo rectification of a StereoRig, and the maps between raw and rectified pixels.
//
// Rectified frames are those of cv::stereoRectify (CALIB_ZERO_DISPARITY, alpha = 0 keeps
// the focal length at about the rig's): both rectified cameras share the focal length f and
// the principal point (cx, cy), rows correspond, and a point at depth Z_rect appears at
// disparity d = x_left - x_right = f * B / Z_rect > 0. The rectified left frame is the left
// camera frame rotated by R1: X_rect = R1 * X_left.
//
// Per frame only regions of interest are remapped (RemapRectifiedRoi), never whole frames.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "drogue/camera/stereo_rig.h"

namespace drogue {

enum class Camera { kLeft, kRight };

struct Rectification {
  cv::Matx33d R1, R2;  // rectified_from_camera rotations, left and right
  cv::Matx34d P1, P2;  // rectified projection matrices (P2 holds -f*B in P2(0,3))
  double focal_px = 0;
  double cx_px = 0, cy_px = 0;
  double baseline_mm = 0;

  // Disparity of a point at depth z_mm (rectified frame), px; and its inverse.
  double DisparityAtDepth(double z_mm) const { return focal_px * baseline_mm / z_mm; }
  double DepthAtDisparity(double disparity_px) const {
    return focal_px * baseline_mm / disparity_px;
  }
};

// Calls cv::stereoRectify on the rig. Throws InputError for a rig whose cameras are not
// side by side (rectified baseline not horizontal).
Rectification ComputeRectification(const StereoRig& rig);

// Raw (distorted) pixels of one camera -> rectified pixels of the same camera. The inverse
// of the lens distortion is iterated to 1e-10 px.
std::vector<cv::Point2d> RawToRectified(const StereoRig& rig, const Rectification& rect,
                                        Camera camera, const std::vector<cv::Point2d>& raw_px);
// Rectified pixels -> raw (distorted) pixels of the same camera (exact: cv::projectPoints).
std::vector<cv::Point2d> RectifiedToRaw(const StereoRig& rig, const Rectification& rect,
                                        Camera camera,
                                        const std::vector<cv::Point2d>& rectified_px);

// The rectified image of one camera over `roi_rectified_px` (a rectangle of rectified
// pixels), sampled bilinearly from the raw image: output pixel (i, j) is rectified pixel
// (roi.x + j, roi.y + i). Only the ROI's map is computed. Pixels that map outside the raw
// image are 0.
cv::Mat RemapRectifiedRoi(const cv::Mat& raw_image, const StereoRig& rig,
                          const Rectification& rect, Camera camera, cv::Rect roi_rectified_px);

// Triangulates a rectified correspondence: left rectified pixel (x, y) and disparity d > 0
// -> the point in the left camera frame, mm (X_rect = B/d * (x - cx, y - cy, f), then
// X_left = R1^T * X_rect).
cv::Point3d TriangulateRectified(const Rectification& rect, cv::Point2d left_rectified_px,
                                 double disparity_px);

}  // namespace drogue
