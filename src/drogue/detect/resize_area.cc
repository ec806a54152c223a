#include "drogue/detect/resize_area.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>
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

// The taps of every destination padded to the same count (a padded tap: the destination's
// last source pixel with weight 0, which leaves the sum as it is): tap t of destination d at
// d * count + t.
struct PaddedTaps {
  int count = 0;
  std::vector<int> source;
  std::vector<float> weight;
};

PaddedTaps PadTaps(const AreaTaps& taps) {
  const int size = static_cast<int>(taps.first.size()) - 1;
  PaddedTaps padded;
  for (int d = 0; d < size; ++d) padded.count = std::max(padded.count, taps.first[d + 1] - taps.first[d]);
  for (int d = 0; d < size; ++d) {
    const int n = taps.first[d + 1] - taps.first[d];
    for (int t = 0; t < padded.count; ++t) {
      const int k = taps.first[d] + std::min(t, n - 1);
      padded.source.push_back(taps.source[k]);
      padded.weight.push_back(t < n ? taps.weight[k] : 0.f);
    }
  }
  return padded;
}

// The horizontal sums of one source row, `count` taps per destination in order.
inline void SumRow(const uchar* source, const PaddedTaps& taps, int count, float* sums,
                   int size) {
  const int* index = taps.source.data();
  const float* weight = taps.weight.data();
  for (int d = 0; d < size; ++d, index += count, weight += count) {
    float sum = 0;
    for (int t = 0; t < count; ++t) sum += source[index[t]] * weight[t];
    sums[d] = sum;
  }
}

// SumRow with the count known at compile time (the tap loop unrolled, the sum in a register).
template <int kCount>
void SumRowOf(const uchar* source, const PaddedTaps& taps, float* sums, int size) {
  SumRow(source, taps, kCount, sums, size);
}

using SumRowFn = void (*)(const uchar*, const PaddedTaps&, float*, int);
template <int... kCounts>
constexpr std::array<SumRowFn, sizeof...(kCounts)> SumRowTable(std::integer_sequence<int, kCounts...>) {
  return {SumRowOf<kCounts>...};
}

}  // namespace

cv::Mat ResizeArea(const cv::Mat& gray8, cv::Size size) {
  CheckInput(!gray8.empty() && gray8.type() == CV_8UC1 && size.width >= 1 &&
                 size.height >= 1 && size.width <= gray8.cols && size.height <= gray8.rows &&
                 size != gray8.size(),
             "ResizeArea: needs an 8-bit gray image and a smaller size");
  // cv::resize's scales, computed as it does.
  const PaddedTaps x_taps = PadTaps(
      MakeAreaTaps(gray8.cols, size.width, 1. / (static_cast<double>(size.width) / gray8.cols)));
  const AreaTaps y_taps = MakeAreaTaps(gray8.rows, size.height,
                                       1. / (static_cast<double>(size.height) / gray8.rows));
  // Up to 16 taps (a reduction by up to 15) unrolled.
  static constexpr auto kSumRows = SumRowTable(std::make_integer_sequence<int, 17>());
  cv::Mat resized(size, CV_8UC1);
  std::vector<float> row_sums(size.width), sums(size.width);
  int summed_row = -1;  // the source row in row_sums
  for (int dy = 0; dy < size.height; ++dy) {
    std::fill(sums.begin(), sums.end(), 0.f);
    for (int k = y_taps.first[dy]; k < y_taps.first[dy + 1]; ++k) {
      const int sy = y_taps.source[k];
      if (sy != summed_row) {
        const uchar* source = gray8.ptr<uchar>(sy);
        if (x_taps.count < static_cast<int>(kSumRows.size())) {
          kSumRows[x_taps.count](source, x_taps, row_sums.data(), size.width);
        } else {
          SumRow(source, x_taps, x_taps.count, row_sums.data(), size.width);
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
