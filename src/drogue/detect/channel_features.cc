#include "drogue/detect/channel_features.h"

#include <cmath>

#include <opencv2/imgproc.hpp>

#include "drogue/util/error.h"

namespace drogue {
namespace {

// The bin from atan2's angle, the definition OrientationBin follows.
int AtanOrientationBin(float gx, float gy) {
  float angle = std::atan2(gy, gx);  // (-π, π]
  if (angle < 0) angle += static_cast<float>(CV_PI);
  return std::min(kNumOrientations - 1, static_cast<int>(angle * (kNumOrientations / CV_PI)));
}

constexpr int kNearEdge = -1;

// OrientationBin without atan2, or kNearEdge within a margin of a bin edge (or of 0 and π):
// folded to y >= 0 (adding π to a negative angle), the angle is past edge k when
// sin(angle - edge_k) > 0.
inline int BinAwayFromEdges(float gx, float gy) {
  static_assert(kNumOrientations == 6, "bin edges at multiples of 30 degrees");
  constexpr float kSqrt3Half = 0.8660254f;
  constexpr float kEdgeCos[] = {kSqrt3Half, 0.5f, 0, -0.5f, -kSqrt3Half};  // edges 1..5
  constexpr float kEdgeSin[] = {0.5f, kSqrt3Half, 1, kSqrt3Half, 0.5f};
  // Far beyond the float round-off of atan2 and of the products below, relative to |g|.
  constexpr float kEdgeMargin = 1e-4f;
  const float x = gy < 0 ? -gx : gx;
  const float y = gy < 0 ? -gy : gy;
  const float margin = kEdgeMargin * (std::abs(x) + y);
  bool near_edge = y <= margin;
  int bin = 0;
  for (int k = 0; k < kNumOrientations - 1; ++k) {
    const float d = y * kEdgeCos[k] - x * kEdgeSin[k];  // |g| sin(angle - edge)
    near_edge |= std::abs(d) <= margin;
    bin += d > 0;
  }
  return near_edge ? kNearEdge : bin;
}

}  // namespace

int OrientationBin(float gx, float gy) {
  const int bin = BinAwayFromEdges(gx, gy);
  return bin == kNearEdge ? AtanOrientationBin(gx, gy) : bin;
}

Channels ComputeChannels(const cv::Mat& gray8, int grid_px) {
  CheckInput(!gray8.empty() && gray8.type() == CV_8UC1 && gray8.cols >= kCellPx &&
                 gray8.rows >= kCellPx,
             "ComputeChannels: the image must be an 8-bit gray image of at least one cell");
  CheckInput(grid_px >= 1 && kCellPx % grid_px == 0,
             "ComputeChannels: grid_px must divide the cell side");
  constexpr int kNormalizationPx = 11;   // box of the local magnitude mean, px
  constexpr float kNormalizationEps = 0.01f;
  cv::Mat gray;
  gray8.convertTo(gray, CV_32F, 1.0 / 255);
  cv::Mat gx, gy, magnitude, local_mean;
  cv::Sobel(gray, gx, CV_32F, 1, 0, 3, 1.0 / 8, 0, cv::BORDER_REFLECT);
  cv::Sobel(gray, gy, CV_32F, 0, 1, 3, 1.0 / 8, 0, cv::BORDER_REFLECT);
  cv::magnitude(gx, gy, magnitude);
  cv::boxFilter(magnitude, local_mean, CV_32F, {kNormalizationPx, kNormalizationPx},
                {-1, -1}, true, cv::BORDER_REFLECT);
  magnitude /= local_mean + kNormalizationEps;

  // Sums over grid_px × grid_px blocks, each pixel's magnitude in its orientation's plane;
  // then every cell is the sum of (kCellPx / grid_px)² blocks.
  const int g = grid_px;
  const cv::Size blocks(gray.cols / g, gray.rows / g);
  std::vector<cv::Mat> sums(kNumChannels);
  for (cv::Mat& sum : sums) sum = cv::Mat::zeros(blocks, CV_32F);
  std::vector<int> bins(gray.cols);
  for (int y = 0; y < blocks.height * g; ++y) {
    const float* gray_row = gray.ptr<float>(y);
    const float* gx_row = gx.ptr<float>(y);
    const float* gy_row = gy.ptr<float>(y);
    const float* m_row = magnitude.ptr<float>(y);
    for (int x = 0; x < gray.cols; ++x) bins[x] = BinAwayFromEdges(gx_row[x], gy_row[x]);
    float* sum_rows[kNumChannels];
    for (int c = 0; c < kNumChannels; ++c) sum_rows[c] = sums[c].ptr<float>(y / g);
    for (int u = 0, x = 0; u < blocks.width; ++u) {
      for (int k = 0; k < g; ++k, ++x) {
        sum_rows[0][u] += gray_row[x];
        sum_rows[1][u] += m_row[x];
        if (m_row[x] == 0) continue;  // (every bin's sum stays the same)
        const int bin = bins[x] == kNearEdge ? AtanOrientationBin(gx_row[x], gy_row[x]) : bins[x];
        sum_rows[2 + bin][u] += m_row[x];
      }
    }
  }
  const int n = kCellPx / g;
  const cv::Rect cells(0, 0, (gray.cols - kCellPx) / g + 1, (gray.rows - kCellPx) / g + 1);
  Channels channels;
  channels.grid_px = g;
  cv::Mat buffer(kNumChannels * cells.height, cells.width, CV_32F);
  for (int c = 0; c < kNumChannels; ++c) {
    cv::Mat cell_sums;
    cv::boxFilter(sums[c], cell_sums, CV_32F, {n, n}, {0, 0}, false, cv::BORDER_CONSTANT);
    cv::Mat plane = buffer.rowRange(c * cells.height, (c + 1) * cells.height);
    cell_sums(cells).convertTo(plane, CV_32F, 1.0 / (kCellPx * kCellPx));
    channels.planes.push_back(plane);
  }
  return channels;
}

void WindowFeatures(const Channels& channels, int x0, int y0, float* features) {
  const int g = channels.grid_px;
  const int step = kCellPx / g;
  for (const cv::Mat& plane : channels.planes) {
    for (int i = 0; i < kCells; ++i) {
      const float* row = plane.ptr<float>(y0 / g + i * step) + x0 / g;
      for (int j = 0; j < kCells; ++j) *features++ = row[j * step];
    }
  }
}

std::vector<int> FeatureOffsets(const Channels& channels) {
  const int stride = static_cast<int>(channels.planes[0].step1());
  const int plane_size = channels.planes[0].rows * stride;
  const int step = kCellPx / channels.grid_px;
  std::vector<int> offsets;
  for (int c = 0; c < kNumChannels; ++c) {
    for (int i = 0; i < kCells; ++i) {
      for (int j = 0; j < kCells; ++j) offsets.push_back(c * plane_size + i * step * stride + j * step);
    }
  }
  return offsets;
}

}  // namespace drogue
