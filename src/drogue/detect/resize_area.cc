#include "drogue/detect/resize_area.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "drogue/util/error.h"

namespace drogue {
namespace {

// The taps of one axis in OpenCV's order (computeResizeAreaTab): destination pixel d covers
// source [d scale, (d + 1) scale); a partly covered source pixel weighs its covered part.
struct AreaTaps {
  std::vector<int> first;   // taps of destination d: [first[d], first[d + 1])
  std::vector<int> source;
  std::vector<float> weight;
};

AreaTaps MakeAreaTaps(int source_size, int size, double scale) {
  AreaTaps taps;
  const auto add = [&](int s, double w) {
    taps.source.push_back(s);
    taps.weight.push_back(static_cast<float>(w));
  };
  for (int d = 0; d < size; ++d) {
    taps.first.push_back(static_cast<int>(taps.source.size()));
    const double begin = d * scale;
    const double end = begin + scale;
    const double cell = std::min(scale, source_size - begin);
    const int s2 = std::min(cvFloor(end), source_size - 1);
    const int s1 = std::min(cvCeil(begin), s2);
    if (s1 - begin > 1e-3) add(s1 - 1, (s1 - begin) / cell);
    for (int s = s1; s < s2; ++s) add(s, 1.0 / cell);
    if (end - s2 > 1e-3) add(s2, std::min(std::min(end - s2, 1.0), cell) / cell);
  }
  taps.first.push_back(static_cast<int>(taps.source.size()));
  return taps;
}

}  // namespace

cv::Mat ResizeArea(const cv::Mat& gray8, cv::Size size) {
  CheckInput(!gray8.empty() && gray8.type() == CV_8UC1 && size.width >= 1 &&
                 size.height >= 1 && size.width <= gray8.cols && size.height <= gray8.rows &&
                 size != gray8.size(),
             "ResizeArea: needs an 8-bit gray image and a smaller size");
  // cv::resize's scales, computed as it does.
  const AreaTaps x_taps =
      MakeAreaTaps(gray8.cols, size.width, 1. / (static_cast<double>(size.width) / gray8.cols));
  const AreaTaps y_taps = MakeAreaTaps(gray8.rows, size.height,
                                       1. / (static_cast<double>(size.height) / gray8.rows));
  cv::Mat resized(size, CV_8UC1);
  std::vector<float> row_sums(size.width), sums(size.width);
  int summed_row = -1;  // the source row in row_sums
  for (int dy = 0; dy < size.height; ++dy) {
    std::fill(sums.begin(), sums.end(), 0.f);
    for (int k = y_taps.first[dy]; k < y_taps.first[dy + 1]; ++k) {
      const int sy = y_taps.source[k];
      if (sy != summed_row) {
        const uchar* source = gray8.ptr<uchar>(sy);
        for (int dx = 0; dx < size.width; ++dx) {
          float sum = 0;
          for (int t = x_taps.first[dx]; t < x_taps.first[dx + 1]; ++t) {
            sum += source[x_taps.source[t]] * x_taps.weight[t];
          }
          row_sums[dx] = sum;
        }
        summed_row = sy;
      }
      const float beta = y_taps.weight[k];
      for (int dx = 0; dx < size.width; ++dx) sums[dx] += beta * row_sums[dx];
    }
    uchar* out = resized.ptr<uchar>(dy);
    for (int dx = 0; dx < size.width; ++dx) out[dx] = cv::saturate_cast<uchar>(sums[dx]);
  }
  return resized;
}

}  // namespace drogue
