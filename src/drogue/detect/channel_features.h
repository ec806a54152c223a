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
constexpr int kNumOrientations = kNumChannels - 2;
constexpr int kNumFeatures = kNumChannels * kCells * kCells;

// The cell means of the kNumChannels channels of an image at every grid_px-th pixel: element
// (u, v) of a plane (CV_32FC1, all of one size) is the mean of that channel over the cell
// [u g, u g + kCellPx) × [v g, v g + kCellPx), g = grid_px, for every such cell inside the
// image. A scan with a window step that is a multiple of g needs no other cells. The planes
// are consecutive row blocks of one continuous buffer (plane c starts c × its rows × cols
// floats after plane 0), so one offset from plane 0 reaches any channel.
struct Channels {
  int grid_px = 1;
  std::vector<cv::Mat> planes;
};

// The channels of an 8-bit gray image of at least kCellPx × kCellPx; grid_px divides kCellPx.
Channels ComputeChannels(const cv::Mat& gray8, int grid_px = 1);

// The orientation bin in [0, kNumOrientations) of the gradient (gx, gy): its angle folded to
// [0, π), over π / kNumOrientations, rounded down (atan2's angle, computed without atan2
// away from the bin edges).
int OrientationBin(float gx, float gy);

// The features of the window whose upper-left pixel is (x0, y0), multiples of grid_px:
// feature c * kCells² + i * kCells + j is channel c's cell at (x0 + j * kCellPx,
// y0 + i * kCellPx). The window must lie inside the image.
void WindowFeatures(const Channels& channels, int x0, int y0, float* features);

// The offset of every feature from the window's upper-left element of plane 0 of `channels`
// (into the planes' one buffer): for scanning without copying features.
std::vector<int> FeatureOffsets(const Channels& channels);

}  // namespace drogue
