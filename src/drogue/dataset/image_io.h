// Reading camera images: 8-bit gray, whatever the file holds (gray, color, 16-bit).
#pragma once

#include <string>

#include <opencv2/core.hpp>

namespace drogue {

// Reads `path` as an 8-bit gray image (color converted, 16-bit scaled down). Throws
// InputError naming the file if it is missing, unreadable or empty.
cv::Mat ReadGrayImage(const std::string& path);

}  // namespace drogue
