#include "drogue/pipeline/stage_one.h"

#include "drogue/util/error.h"
#include "drogue/util/timer.h"

namespace drogue {

void StageOneOptions::Check() const {
  detector.Check();
  tracker.Check();
}

StageOne::StageOne(const StageOneOptions& options)
    : detector_(CreateDetector(options.detector)), tracker_(options.tracker) {
  options.Check();
}

StageOneResult StageOne::Next(const cv::Mat& left_gray_full) {
  StageOneResult result;
  Timer timer;
  if (tracker_.tracking()) {
    const TrackResult tracked = tracker_.Update(left_gray_full);
    result.track_ms = timer.ElapsedMs();
    if (tracked.success) {
      result.found = true;
      result.box_full_px = tracked.box_full_px;
      return result;
    }
    result.message = "track: " + tracked.message;
  }
  timer.Restart();
  const DetectionResult detection = detector_->Detect(left_gray_full);
  result.detect_ms = timer.ElapsedMs();
  result.detected = true;
  auto add = [&](const std::string& part) {
    result.message += (result.message.empty() ? "" : "; ") + part;
  };
  if (!detection.success) {
    add("detect: " + detection.message);
    return result;
  }
  const cv::Rect2d image(0, 0, left_gray_full.cols, left_gray_full.rows);
  result.box_full_px = detection.detections.front().box_full_px & image;
  try {
    tracker_.Init(left_gray_full, result.box_full_px);
  } catch (const InputError& e) {  // a detection KCF cannot start on (e.g. at the border)
    add(std::string("track: ") + e.what());
    return result;
  }
  result.found = true;
  return result;
}

void StageOne::Feedback(bool drogue_found) {
  if (!drogue_found) tracker_.MarkLost();
}

}  // namespace drogue
