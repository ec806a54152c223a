#include "drogue/dataset/image_io.h"

#include <filesystem>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "drogue/util/error.h"

namespace drogue {

cv::Mat ReadGrayImage(const std::string& path) {
  CheckInput(std::filesystem::is_regular_file(path), path + ": no such image file");
  cv::Mat image = cv::imread(path, cv::IMREAD_ANYDEPTH | cv::IMREAD_GRAYSCALE);
  CheckInput(!image.empty(), path + ": not a readable image");
  if (image.depth() == CV_16U) image.convertTo(image, CV_8U, 1.0 / 257);
  CheckInput(image.type() == CV_8UC1, path + ": unsupported pixel format");
  return image;
}

}  // namespace drogue
