// Area resampling of a gray image to a smaller size: the result of
// cv::resize(..., cv::INTER_AREA) at a non-integer factor, bit for bit, faster.
//
// OpenCV (imgproc/resize.cpp, ResizeArea_Invoker) weights every source pixel by its overlap
// with the destination pixel's area (a table of (destination, source, weight) taps per axis)
// and accumulates the taps through memory, once per (destination row, source row) pair. We
// use the same tables and the same float operations in the same order, but sum each
// destination pixel's horizontal taps in a register and each source row once: the pyramid
// of the detector's scan spends most of its time here.
#pragma once

#include <opencv2/core.hpp>

namespace drogue {

// `gray8` (CV_8UC1) resampled to `size`, at most its size on each side and smaller on one.
// Throws InputError otherwise.
cv::Mat ResizeArea(const cv::Mat& gray8, cv::Size size);

}  // namespace drogue
