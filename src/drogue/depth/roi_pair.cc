#include "drogue/depth/roi_pair.h"

#include <algorithm>
#include <cmath>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "drogue/util/error.h"

namespace drogue {

void RoiPairOptions::Check() const {
  CheckInput(min_depth_mm > 0, "roi: min_depth_mm must be positive");
  CheckInput(max_depth_mm > min_depth_mm && std::isfinite(max_depth_mm),
             "roi: max_depth_mm must be finite and exceed min_depth_mm");
  CheckInput(margin_px >= 0, "roi: margin_px must be non-negative");
  CheckInput(min_size_px >= 4, "roi: min_size_px must be at least 4");
}

RectificationMaps ComputeRectificationMaps(const StereoRig& rig, const Rectification& rect) {
  const cv::Matx33d rectified_k(rect.focal_px, 0, rect.cx_px, 0, rect.focal_px, rect.cy_px, 0, 0,
                                1);
  RectificationMaps maps;
  cv::initUndistortRectifyMap(rig.K1, rig.D1, rect.R1, rectified_k, rig.image_size, CV_16SC2,
                              maps.left_xy, maps.left_fraction);
  cv::initUndistortRectifyMap(rig.K2, rig.D2, rect.R2, rectified_k, rig.image_size, CV_16SC2,
                              maps.right_xy, maps.right_fraction);
  return maps;
}

namespace {

cv::Mat RemapRoi(const cv::Mat& raw_image, const StereoRig& rig, const Rectification& rect,
                 Camera camera, const cv::Rect& roi_px, const RectificationMaps* maps) {
  if (!maps || (roi_px & cv::Rect(cv::Point(0, 0), rig.image_size)) != roi_px)
    return RemapRectifiedRoi(raw_image, rig, rect, camera, roi_px);
  const bool left = camera == Camera::kLeft;
  cv::Mat out;
  cv::remap(raw_image, out, (left ? maps->left_xy : maps->right_xy)(roi_px),
            (left ? maps->left_fraction : maps->right_fraction)(roi_px), cv::INTER_LINEAR,
            cv::BORDER_CONSTANT, cv::Scalar(0));
  return out;
}

}  // namespace

RoiPair MakeRoiPair(const RoiPairOptions& options, const StereoRig& rig,
                    const Rectification& rect, const cv::Mat& left_raw, const cv::Mat& right_raw,
                    const cv::Rect2d& box_raw_px, const RectificationMaps* maps) {
  options.Check();
  RoiPair roi;
  if (box_raw_px.width < options.min_size_px || box_raw_px.height < options.min_size_px) {
    roi.message = "box smaller than " + std::to_string(options.min_size_px) + " px";
    return roi;
  }
  // The rectified image of the box's outline (its sides sampled every few pixels: under
  // distortion the sides are curves).
  std::vector<cv::Point2d> outline;
  constexpr int kSamplesPerSide = 16;
  for (int i = 0; i <= kSamplesPerSide; ++i) {
    const double t = static_cast<double>(i) / kSamplesPerSide;
    const double x = box_raw_px.x + t * box_raw_px.width;
    const double y = box_raw_px.y + t * box_raw_px.height;
    outline.insert(outline.end(), {{x, box_raw_px.y},
                                   {x, box_raw_px.y + box_raw_px.height},
                                   {box_raw_px.x, y},
                                   {box_raw_px.x + box_raw_px.width, y}});
  }
  const cv::Rect2d outline_rect =
      BoundingBoxPx(RawToRectified(rig, rect, Camera::kLeft, outline));
  const int m = options.margin_px;
  roi.left_roi_rect_px =
      cv::Rect(cv::Point(static_cast<int>(std::floor(outline_rect.x)) - m,
                         static_cast<int>(std::floor(outline_rect.y)) - m),
               cv::Point(static_cast<int>(std::ceil(outline_rect.br().x)) + m + 1,
                         static_cast<int>(std::ceil(outline_rect.br().y)) + m + 1));
  roi.min_disparity_px = rect.DisparityAtDepth(options.max_depth_mm);
  roi.max_disparity_px = rect.DisparityAtDepth(options.min_depth_mm);
  const cv::Rect image(cv::Point(0, 0), rig.image_size);
  // Right columns: x_right = x_left - d for every d of the depth range, clipped to the image
  // (a drogue nearer than the image allows cannot be there anyway).
  const cv::Rect right_wanted(
      cv::Point(roi.left_roi_rect_px.x - static_cast<int>(std::ceil(roi.max_disparity_px)),
                roi.left_roi_rect_px.y),
      cv::Point(roi.left_roi_rect_px.br().x - static_cast<int>(std::floor(roi.min_disparity_px)),
                roi.left_roi_rect_px.br().y));
  // Only the columns are clipped: both ROIs keep the same rows, so that rows correspond.
  const int x0_right = std::max(right_wanted.x, 0);
  const int x1_right = std::min(right_wanted.br().x, image.width);
  roi.right_roi_rect_px = cv::Rect(x0_right, right_wanted.y, std::max(x1_right - x0_right, 0),
                                   right_wanted.height);
  if (roi.right_roi_rect_px.width < roi.left_roi_rect_px.width) {
    roi.message = "the drogue's right-image region is outside the right image";
    return roi;
  }
  roi.left = RemapRoi(left_raw, rig, rect, Camera::kLeft, roi.left_roi_rect_px, maps);
  roi.right = RemapRoi(right_raw, rig, rect, Camera::kRight, roi.right_roi_rect_px, maps);
  roi.success = true;
  return roi;
}

}  // namespace drogue
