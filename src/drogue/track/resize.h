// Stage 1 of the paper (section 2.1): the adaptive resize scale of eq. 1 and the
// compensation of the tracking box into a ROI (section 3.2).
//
// Which "width" eq. 1 means. The paper compresses "the large image by adaptive
// coefficients" chosen from a width. Read as the image width, every 1936-px frame of the
// paper's GT1920 gives 4, so eq. 1 would be a constant and its table pointless. We read it
// as the width of the region being processed: for tracking, the width of the target's box
// in full-resolution pixels, so the scale adapts to distance. At the paper's setting
// (D = 200 mm, L ≈ 2 m, f ≈ 2788 px) the box is ≈ 280 px wide, which gives resize_scale 2,
// consistent with the "× 2" of eq. 2 and with range = resize_scale × grid ≈ 10 px for a
// 5-px grid. For detection, when no box is known yet, the region is the whole image, whose
// width (1936 px) gives 4: the detector's own option (detect/detector.h) defaults to that.
//
// Reduced images are util/image.h's ReduceImage (shared with the detector), so a box maps
// exactly by division: box_reduced_px = box_full_px / resize_scale (cv::Rect x is the index
// of the first column, i.e. the left edge is at x - 0.5 in the pixel-center convention of
// camera/stereo_rig.h, and both edges scale by the same factor).
#pragma once

#include <opencv2/core.hpp>

namespace drogue {

// Eq. 1: 1 for width < 200, 2 for 200 <= width < 400, 3 for 400 <= width < 600, 4 for
// width >= 600 (width in full-resolution pixels). Throws InputError for a negative width.
int ResizeScale(double width_px);

// Box conversions between full-resolution and reduced pixels (exact; see above).
cv::Rect2d ToReducedPx(const cv::Rect2d& box_full_px, int resize_scale);
cv::Rect2d ToFullPx(const cv::Rect2d& box_reduced_px, int resize_scale);

struct CompensationOptions {
  // Grid (mesh) size of the compensation, full-resolution pixels per unit of resize_scale.
  // 5 px gives the paper's range ≈ 10 px at its resize_scale 2 (section 3.2).
  double grid_px = 5.0;

  void Check() const;
};

// Section 3.2: the ROI is the tracking box expanded by range = resize_scale × grid_px on
// every side, clipped to the image, so that the parts of the ring that the (reduced,
// scale-blind) tracker leaves outside its box are covered. Throws InputError for a bad
// option, a scale < 1, an empty image size or an empty box.
cv::Rect2d CompensateBox(const CompensationOptions& options, const cv::Rect2d& box_full_px,
                         int resize_scale, cv::Size image_size);

}  // namespace drogue
