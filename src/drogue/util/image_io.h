// Reading camera images: 8-bit gray, whatever the file holds (gray, color, 16-bit).
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

namespace drogue {

// The largest image read, in pixels (8192 x 8192; camera frames have a few megapixels). The
// header's size is checked before any pixel is decoded, so a tiny file announcing a huge
// size costs neither memory nor time.
constexpr std::int64_t kMaxImagePixels = std::int64_t{8192} * 8192;

// The size a PNG (IHDR), JPEG (first SOFn marker), BMP, PNM (P1..P6) or classic TIFF (first
// directory) header announces; nullopt for another format or a header that cannot be parsed.
std::optional<cv::Size> ImageSizeFromHeader(const std::string& path);

// Reads `path` as an 8-bit gray image (color converted, 16-bit scaled down). Throws
// InputError naming the file if it is missing or not a regular file, is not one of the
// formats above, its header claims more than kMaxImagePixels, or it is unreadable or empty.
// The decoder's own messages (libpng's warnings) are kept off stderr: the error names the
// file instead.
cv::Mat ReadGrayImage(const std::string& path);

}  // namespace drogue
