#include "drogue/util/image.h"

#include <opencv2/imgproc.hpp>

#include "drogue/util/error.h"

namespace drogue {

cv::Mat ReduceImage(const cv::Mat& image, int factor) {
  CheckInput(!image.empty(), "ReduceImage: empty image");
  CheckInput(factor >= 1, "ReduceImage: factor must be >= 1");
  const cv::Size reduced(image.cols / factor, image.rows / factor);
  CheckInput(reduced.area() > 0, "ReduceImage: image smaller than the factor");
  if (factor == 1) return image;
  cv::Mat reduced_image;
  const cv::Rect cropped(0, 0, reduced.width * factor, reduced.height * factor);
  cv::resize(image(cropped), reduced_image, reduced, 0, 0, cv::INTER_AREA);
  return reduced_image;
}

}  // namespace drogue
