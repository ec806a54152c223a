// The annotated video of `drogue track --overlay OUT`: each left frame in color with its
// result drawn on it.
#pragma once

#include <optional>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

#include "drogue/camera/stereo_rig.h"
#include "drogue/dataset/results.h"
#include "drogue/util/file.h"

namespace drogue {

// The color of the filled dot at an ok frame's center_px (BGR): pure red, which the drogue's
// gray frames never hold, so a test can find it after video compression.
inline const cv::Scalar kOverlayCenterColor(0, 0, 255);
// Radius of that dot, px: large enough to survive MJPG's 8x8 blocks at its center pixel.
constexpr int kOverlayCenterDotPx = 4;

// The left image (gray) in color with: the box (green), the center as a red dot inside a
// yellow circle of radius 3 sigma_px (at least 8 px, so that it shows), the axis as a cyan
// line from the center to the projection of center_mm + 200 mm * axis, and a text line
// "frame N  ok  confidence C  sigma S px" at the top left. A lost frame gets a red border
// and "frame N  LOST: message" in red.
cv::Mat DrawOverlay(const cv::Mat& left_gray, const FrameResult& result, const StereoRig& rig);

// Writes the overlays of a run to OUT: a video when OUT ends in .avi (Motion JPEG) or .mp4
// (MPEG-4 part 2), at `fps`; else a directory of PNGs named by frame id (NNNNNN.png).
// Written under a temporary name and renamed by Commit() (util/file.h). Throws InputError
// naming OUT for another extension or when it cannot be written.
class OverlayWriter {
 public:
  OverlayWriter(const std::string& out, double fps);
  // Adds one frame: its left image (gray; for an unreadable frame, empty or of another size
  // than the rig's, a black image) and result.
  void Add(const cv::Mat& left_gray, const FrameResult& result, const StereoRig& rig);
  void Commit();

 private:
  std::string out_;
  double fps_;
  bool video_;
  int fourcc_ = 0;
  AtomicOutput output_;
  cv::VideoWriter writer_;
};

}  // namespace drogue
