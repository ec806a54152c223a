// Aggregated channel features (Dollár et al., "Fast feature pyramids", the features of
// OpenCV's WaldBoost detector) for the boosted drogue detector.
//
// Channels of a gray image (scaled to [0, 1]): the gray value, the gradient magnitude
// normalized by its local mean (11×11 box + 0.01, so contrast and lighting matter little),
// and that normalized magnitude split into 6 orientation bins over [0, π). Each channel is
// averaged over kCellPx × kCellPx cells; a detection window of kWindowPx × kWindowPx holds
// kCells × kCells cells of every channel: kNumFeatures features. The drogue's box (its
// outline) fills the central kObjectPx × kObjectPx of the window, leaving one cell of
// context on every side.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

namespace drogue {

constexpr int kWindowPx = 32;                 // detection window side, level px
constexpr int kObjectPx = 24;                 // object box side inside the window, level px
constexpr int kCellPx = 4;                    // aggregation cell side, level px
constexpr int kCells = kWindowPx / kCellPx;   // cells per window side
constexpr int kNumChannels = 8;               // gray, magnitude, 6 orientations
constexpr int kNumFeatures = kNumChannels * kCells * kCells;

// The kNumChannels aggregated channels of an 8-bit gray image, CV_32FC1 of its size: at
// (x, y) the mean of the channel over the cell [x, x + kCellPx) × [y, y + kCellPx).
std::vector<cv::Mat> ComputeChannels(const cv::Mat& gray8);

// The features of the window whose upper-left pixel is (x0, y0): feature
// c * kCells² + i * kCells + j is channel c at (x0 + j * kCellPx, y0 + i * kCellPx). The
// window must lie inside the channels.
void WindowFeatures(const std::vector<cv::Mat>& channels, int x0, int y0, float* features);

// Offsets of every feature from the window's upper-left pixel in a channel plane of row
// stride `stride` floats, and its channel: for scanning without copying features.
struct FeatureLayout {
  std::vector<int> channel;
  std::vector<int> offset;
};
FeatureLayout MakeFeatureLayout(int stride);

}  // namespace drogue
