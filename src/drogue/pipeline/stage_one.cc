#include "drogue/pipeline/stage_one.h"

#include <algorithm>

#include "drogue/util/error.h"
#include "drogue/util/timer.h"

namespace drogue {
namespace {

// The detector scans down to the weak threshold; strong stays the configured threshold.
DetectorOptions ScanOptions(const StageOneOptions& options) {
  DetectorOptions scan = options.detector;
  scan.score_threshold = std::min(options.weak_score_threshold, options.detector.score_threshold);
  return scan;
}

}  // namespace

void StageOneOptions::Check() const {
  detector.Check();
  tracker.Check();
  CheckInput(weak_min_confidence >= 0 && weak_min_confidence <= 1,
             "StageOneOptions.weak_min_confidence must be in [0, 1]");
  CheckInput(max_candidates >= 1, "StageOneOptions.max_candidates must be >= 1");
}

StageOne::StageOne(const StageOneOptions& options)
    : options_(options), tracker_(options.tracker) {
  options.Check();
  detector_ = CreateDetector(ScanOptions(options));
}

TrackStep StageOne::Track(const cv::Mat& left_gray_full) {
  TrackStep step;
  if (!tracker_.tracking()) return step;
  Timer timer;
  const TrackResult tracked = tracker_.Update(left_gray_full);
  step.ms = timer.ElapsedMs();
  if (tracked.success) {
    step.box_full_px = tracked.box_full_px;
  } else {
    step.message = "track: " + tracked.message;
  }
  return step;
}

DetectStep StageOne::Detect(const cv::Mat& left_gray_full) const {
  DetectStep step;
  Timer timer;
  const DetectionResult detection = detector_->Detect(left_gray_full);
  step.ms = timer.ElapsedMs();
  if (!detection.success) {
    step.message = "detect: " + detection.message;
    return step;
  }
  const cv::Rect2d image(0, 0, left_gray_full.cols, left_gray_full.rows);
  for (const Detection& d : detection.detections) {
    if (static_cast<int>(step.candidates.size()) == options_.max_candidates) break;
    step.candidates.push_back(
        {d.box_full_px & image, d.score, d.score < options_.detector.score_threshold});
  }
  return step;
}

bool StageOne::Verifies(const Candidate& candidate, bool success, double confidence) const {
  return success && (!candidate.weak || confidence >= options_.weak_min_confidence);
}

std::string StageOne::Found(const cv::Mat& left_gray_full, const cv::Rect2d& box_full_px,
                            const std::optional<cv::Rect2d>& measured_outline_px) {
  if (!tracker_.tracking()) {
    try {
      tracker_.Init(left_gray_full, box_full_px);
    } catch (const InputError& e) {  // a box KCF cannot start on (e.g. at the border)
      return std::string("track: ") + e.what();
    }
  }
  if (!measured_outline_px) return "";
  const CorrectResult corrected = tracker_.Correct(*measured_outline_px);
  return corrected.accepted ? "" : "track: " + corrected.message;
}

}  // namespace drogue
