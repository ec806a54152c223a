#include "drogue/detect/channel_features.h"

#include <cmath>

#include <opencv2/imgproc.hpp>

#include "drogue/util/error.h"

namespace drogue {

std::vector<cv::Mat> ComputeChannels(const cv::Mat& gray8) {
  CheckInput(!gray8.empty() && gray8.type() == CV_8UC1,
             "ComputeChannels: the image must be a non-empty 8-bit gray image");
  constexpr int kNumOrientations = kNumChannels - 2;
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

  std::vector<cv::Mat> channels(kNumChannels);
  channels[0] = gray;
  channels[1] = magnitude;
  for (int k = 0; k < kNumOrientations; ++k) channels[2 + k] = cv::Mat::zeros(gray.size(), CV_32F);
  for (int y = 0; y < gray.rows; ++y) {
    const float* gx_row = gx.ptr<float>(y);
    const float* gy_row = gy.ptr<float>(y);
    const float* m_row = magnitude.ptr<float>(y);
    for (int x = 0; x < gray.cols; ++x) {
      float angle = std::atan2(gy_row[x], gx_row[x]);  // (-π, π]
      if (angle < 0) angle += static_cast<float>(CV_PI);
      const int bin = std::min(kNumOrientations - 1,
                               static_cast<int>(angle * (kNumOrientations / CV_PI)));
      channels[2 + bin].ptr<float>(y)[x] = m_row[x];
    }
  }
  for (cv::Mat& channel : channels) {
    cv::boxFilter(channel, channel, CV_32F, {kCellPx, kCellPx}, {0, 0}, true,
                  cv::BORDER_REFLECT);
  }
  return channels;
}

void WindowFeatures(const std::vector<cv::Mat>& channels, int x0, int y0, float* features) {
  for (int c = 0; c < kNumChannels; ++c) {
    for (int i = 0; i < kCells; ++i) {
      const float* row = channels[c].ptr<float>(y0 + i * kCellPx) + x0;
      for (int j = 0; j < kCells; ++j) *features++ = row[j * kCellPx];
    }
  }
}

FeatureLayout MakeFeatureLayout(int stride) {
  FeatureLayout layout;
  for (int c = 0; c < kNumChannels; ++c) {
    for (int i = 0; i < kCells; ++i) {
      for (int j = 0; j < kCells; ++j) {
        layout.channel.push_back(c);
        layout.offset.push_back(i * kCellPx * stride + j * kCellPx);
      }
    }
  }
  return layout;
}

}  // namespace drogue
