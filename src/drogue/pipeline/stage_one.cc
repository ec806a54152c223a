#include "drogue/pipeline/stage_one.h"

#include <algorithm>
#include <cmath>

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

// The time of a located frame's stages ("total"), ms.
double TotalMs(const LocateResult& located) {
  return located.timing_ms.empty() ? 0 : located.timing_ms.back().second;
}

// The box of `size` centered on `box`'s center.
cv::Rect2d BoxOfSizeAbout(const cv::Rect2d& box, cv::Size2d size) {
  const cv::Point2d center = (box.tl() + box.br()) / 2;
  return {center - cv::Point2d(size.width, size.height) / 2, size};
}

}  // namespace

void StageOneOptions::Check() const {
  detector.Check();
  tracker.Check();
  prediction.Check();
  CheckInput(weak_min_confidence >= 0 && weak_min_confidence <= 1,
             "StageOneOptions.weak_min_confidence must be in [0, 1]");
  CheckInput(max_candidates >= 1, "StageOneOptions.max_candidates must be >= 1");
  CheckInput(std::isfinite(outline_retry_growth) && outline_retry_growth >= 1,
             "StageOneOptions.outline_retry_growth must be >= 1");
}

StageOne::StageOne(const StageOneOptions& options)
    : options_(options), tracker_(options.tracker), predictor_(options.prediction) {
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

std::optional<MotionPrediction> StageOne::Predict(cv::Size image_size) const {
  if (!options_.predict || !tracker_.tracking()) return std::nullopt;
  std::optional<MotionPrediction> predicted = predictor_.Predict();
  // As much of the box inside the image as the tracker requires of its own.
  if (predicted) {
    const cv::Rect2d& box = predicted->box_full_px;
    const cv::Rect2d image(0, 0, image_size.width, image_size.height);
    if ((box & image).area() < options_.tracker.min_inside_fraction * box.area()) predicted.reset();
  }
  return predicted;
}

cv::Rect2d StageOne::SearchBox(const MotionPrediction& prediction,
                               const CompensationOptions& compensation,
                               cv::Size image_size) const {
  const cv::Rect2d& outline = prediction.box_full_px;
  const cv::Rect2d image(0, 0, image_size.width, image_size.height);
  cv::Rect2d box = CompensateBox(compensation, outline & image, ResizeScale(outline.width),
                                 image_size);
  if (found_box_) {
    box |= BoxOfSizeAbout(outline,
                          found_box_->size_px * (found_box_->depth_mm / prediction.depth_mm)) &
           image;
  }
  return box;
}

LocateResult StageOne::LocateMeasuringOutline(const Locator& locator,
                                              const Dataset::Frame& frame,
                                              const cv::Rect2d& box_full_px,
                                              const LocateHint& hint,
                                              double& retry_ms) const {
  LocateResult located = locator.Locate(frame.left, frame.right, box_full_px, hint);
  if (!located.success || located.center.outline_box_px || !locator.MeasuresOutline() ||
      options_.outline_retry_growth == 1)
    return located;
  const cv::Rect2d grown =
      BoxOfSizeAbout(box_full_px, box_full_px.size() * options_.outline_retry_growth) &
      cv::Rect2d(0, 0, frame.left.cols, frame.left.rows);
  LocateResult retried = locator.Locate(frame.left, frame.right, grown, hint);
  const bool taken = retried.success && retried.center.outline_box_px;
  retry_ms += TotalMs(taken ? located : retried);
  return taken ? retried : located;
}

bool StageOne::Confirms(const MotionPrediction& prediction, const LocateResult& located) const {
  return located.success && located.center.outline_box_px &&
         predictor_.Confirms(prediction, located.center.center_px, located.center.outline_box_px);
}

LocatedFrame StageOne::Locate(const Locator& locator, const Dataset::Frame& frame) {
  LocatedFrame out;
  auto note = [&](const std::string& part) {
    if (!part.empty()) out.message += (out.message.empty() ? "" : "; ") + part;
  };
  double retry_ms = 0;
  // `box`: the box stages 2-3 found the drogue in (none: lost), `detected` whether the
  // detector gave it. A measured outline starts the predictor's history; while it has one,
  // frames without an outline (found the KCF way) continue it with `box`.
  auto finish = [&](const std::optional<cv::Rect2d>& box, bool detected = false) {
    if (retry_ms > 0) out.stage_one_ms.emplace_back("retry", retry_ms);
    depth_hint_mm_.reset();
    const CenterResult* center =
        box && out.located->success && out.located->center.center_in_left_mm
            ? &out.located->center
            : nullptr;
    if (center) depth_hint_mm_ = center->center_in_left_mm->z;
    if (!center) {
      found_box_.reset();
    } else if (detected) {
      found_box_ = FoundBox{box->size(), *depth_hint_mm_};
    }
    if (center && tracker_.tracking() && (center->outline_box_px || predictor_.HasHistory())) {
      predictor_.Measure({center->outline_box_px.value_or(*box), center->center_px,
                          *depth_hint_mm_, center->outline_box_px.has_value()});
    } else {
      predictor_.Reset();
    }
    return std::move(out);
  };
  std::optional<LocateResult>& located = out.located;
  if (const std::optional<MotionPrediction> predicted = Predict(frame.left.size())) {
    LocateHint hint{predicted->depth_mm};
    if (predicted->box_is_outline) hint.outline_box_px = predicted->box_full_px;
    located = locator.Locate(
        frame.left, frame.right,
        SearchBox(*predicted, locator.options().compensation, frame.left.size()), hint);
    if (Confirms(*predicted, *located)) {
      const cv::Rect2d box = *located->center.outline_box_px;
      Timer timer;
      const CorrectResult followed = tracker_.Follow(frame.left, box);
      out.stage_one_ms.emplace_back("track", timer.ElapsedMs());
      note(followed.accepted ? "" : "track: " + followed.message);
      return finish(box);
    }
    retry_ms += TotalMs(*located);
    located.reset();
  }
  const TrackStep tracked = Track(frame.left);
  if (tracked.ms > 0) out.stage_one_ms.emplace_back("track", tracked.ms);
  note(tracked.message);
  if (tracked.box_full_px) {
    located =
        LocateMeasuringOutline(locator, frame, *tracked.box_full_px, {depth_hint_mm_}, retry_ms);
    if (located->success) {
      note(Found(frame.left, *tracked.box_full_px, located->center.outline_box_px));
      return finish(tracked.box_full_px);
    }
    Lost();
    note("tracked box: " + located->message);
  }
  predictor_.Reset();  // a detection starts a new track
  const DetectStep detected = Detect(frame.left);
  out.detector_ran = true;
  out.stage_one_ms.emplace_back("detect", detected.ms);
  note(detected.message);
  for (const Candidate& candidate : detected.candidates) {
    if (located) retry_ms += TotalMs(*located);  // the attempt this one replaces
    located =
        LocateMeasuringOutline(locator, frame, candidate.box_full_px, {}, retry_ms);
    if (Verifies(candidate, located->success, located->center.confidence)) {
      note(Found(frame.left, candidate.box_full_px, located->center.outline_box_px));
      return finish(candidate.box_full_px, true);
    }
    if (located->success) {  // a weak candidate that stages 2-3 are not sure enough of
      located->success = false;
      located->message = "weak detection (score " + cv::format("%.1f", candidate.score) +
                         ") not confirmed: confidence " +
                         cv::format("%.2f", located->center.confidence);
    }
  }
  return finish(std::nullopt);
}

}  // namespace drogue
