// Small image helpers shared by the stages.
//
// Block reduction (the paper's "compression of the large image by adaptive coefficients",
// eq. 1): the image is cropped to a multiple of the factor and each whole factor x factor
// block is averaged (cv::INTER_AREA's exact integer path). Reduced pixel i covers full pixels
// [i f, (i + 1) f), so its center is at (i + 0.5) f - 0.5 in the pixel-center convention of
// camera/stereo_rig.h, and a box maps exactly by division: box_reduced_px = box_full_px / f.
#pragma once

#include <opencv2/core.hpp>

namespace drogue {

// `image` reduced by the integer `factor` >= 1 as above (the image itself for factor 1).
// Throws InputError for an empty image, a factor below 1, or an image smaller than the factor.
cv::Mat ReduceImage(const cv::Mat& image, int factor);

}  // namespace drogue
