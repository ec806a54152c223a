#include "drogue/track/resize.h"

#include "drogue/util/error.h"

namespace drogue {

int ResizeScale(double width_px) {
  CheckInput(width_px >= 0, "ResizeScale: width_px must be >= 0");
  if (width_px < 200) return 1;
  if (width_px < 400) return 2;
  if (width_px < 600) return 3;
  return 4;
}

cv::Rect2d ToReducedPx(const cv::Rect2d& box_full_px, int resize_scale) {
  const double s = resize_scale;
  return {box_full_px.x / s, box_full_px.y / s, box_full_px.width / s, box_full_px.height / s};
}

cv::Rect2d ToFullPx(const cv::Rect2d& box_reduced_px, int resize_scale) {
  const double s = resize_scale;
  return {box_reduced_px.x * s, box_reduced_px.y * s, box_reduced_px.width * s,
          box_reduced_px.height * s};
}

void CompensationOptions::Check() const {
  CheckInput(grid_px >= 0, "CompensationOptions.grid_px must be >= 0");
}

cv::Rect2d CompensateBox(const CompensationOptions& options, const cv::Rect2d& box_full_px,
                         int resize_scale, cv::Size image_size) {
  options.Check();
  CheckInput(resize_scale >= 1, "CompensateBox: resize_scale must be >= 1");
  CheckInput(image_size.area() > 0, "CompensateBox: empty image size");
  CheckInput(box_full_px.width > 0 && box_full_px.height > 0, "CompensateBox: empty box");
  const double range_px = resize_scale * options.grid_px;
  const cv::Rect2d expanded(box_full_px.x - range_px, box_full_px.y - range_px,
                            box_full_px.width + 2 * range_px, box_full_px.height + 2 * range_px);
  return expanded & cv::Rect2d(0, 0, image_size.width, image_size.height);
}

}  // namespace drogue
