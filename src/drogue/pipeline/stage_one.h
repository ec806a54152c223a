// Stage 1 of the paper (section 2.1) in the per-frame loop: detect the drogue when not
// tracking, track it with KCF otherwise, and stop tracking when stages 2-3 do not find the
// drogue in the tracked box (the sequence runner then detects again in the same frame; a
// frame with no drogue is "lost", never a guess).
#pragma once

#include <string>

#include <opencv2/core.hpp>

#include "drogue/detect/detector.h"
#include "drogue/track/tracker.h"

namespace drogue {

struct StageOneOptions {
  DetectorOptions detector;
  TrackerOptions tracker;

  void Check() const;
};

struct StageOneResult {
  bool found = false;
  std::string message;
  cv::Rect2d box_full_px;   // the drogue's box, raw left pixels (valid when found)
  bool detected = false;    // this frame ran the detector (a (re-)detection)
  double detect_ms = 0;
  double track_ms = 0;
};

class StageOne {
 public:
  explicit StageOne(const StageOneOptions& options);

  // The drogue's box in the next left frame (8-bit gray, full resolution).
  StageOneResult Next(const cv::Mat& left_gray_full);
  // What stages 2-3 found in the box Next returned: when they did not find the drogue the
  // tracker stops, and the next frame detects again.
  void Feedback(bool drogue_found);

 private:
  std::unique_ptr<Detector> detector_;
  DrogueTracker tracker_;
};

}  // namespace drogue
