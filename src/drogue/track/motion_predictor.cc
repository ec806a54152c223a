#include "drogue/track/motion_predictor.h"

#include <algorithm>
#include <cmath>

#include "drogue/util/error.h"

namespace drogue {

void MotionPredictorOptions::Check() const {
  CheckInput(std::isfinite(max_center_error_fraction) && max_center_error_fraction >= 0,
             "MotionPredictorOptions.max_center_error_fraction must be >= 0");
  CheckInput(std::isfinite(max_box_error_fraction) && max_box_error_fraction >= 0,
             "MotionPredictorOptions.max_box_error_fraction must be >= 0");
  CheckInput(std::isfinite(max_size_error) && max_size_error >= 0,
             "MotionPredictorOptions.max_size_error must be >= 0");
}

MotionPredictor::MotionPredictor(const MotionPredictorOptions& options) : options_(options) {
  options_.Check();
}

void MotionPredictor::Measure(const MotionPrediction& measured) {
  history_.push_back(measured);
  if (history_.size() > 3) history_.pop_front();
}

void MotionPredictor::Reset() { history_.clear(); }

std::optional<MotionPrediction> MotionPredictor::Predict() const {
  if (history_.size() < 2) return std::nullopt;
  const MotionPrediction& last = history_.back();
  const MotionPrediction& before = history_[history_.size() - 2];
  MotionPrediction next;
  if (history_.size() == 3) {  // constant acceleration
    const MotionPrediction& first = history_.front();
    next.center_px = 3 * last.center_px - 3 * before.center_px + first.center_px;
    next.depth_mm = 3 * last.depth_mm - 3 * before.depth_mm + first.depth_mm;
  } else {  // constant velocity
    next.center_px = 2 * last.center_px - before.center_px;
    next.depth_mm = 2 * last.depth_mm - before.depth_mm;
  }
  if (!(next.depth_mm > 0)) return std::nullopt;
  const double scale = last.depth_mm / next.depth_mm;
  const cv::Rect2d& b = last.box_full_px;
  const cv::Point2d box_center = (b.tl() + b.br()) / 2 + (next.center_px - last.center_px);
  next.box_full_px = cv::Rect2d(box_center.x - scale * b.width / 2,
                                box_center.y - scale * b.height / 2, scale * b.width,
                                scale * b.height);
  next.box_is_outline = last.box_is_outline;
  return next;
}

bool MotionPredictor::Confirms(const MotionPrediction& prediction,
                               const cv::Point2d& measured_center_px,
                               const std::optional<cv::Rect2d>& measured_box_full_px) const {
  const cv::Rect2d& p = prediction.box_full_px;
  const double tolerance_px = options_.max_center_error_fraction * std::max(p.width, p.height);
  if (cv::norm(measured_center_px - prediction.center_px) > tolerance_px) return false;
  if (!measured_box_full_px) return true;
  const cv::Rect2d& m = *measured_box_full_px;
  return cv::norm((m.tl() + m.br()) / 2 - (p.tl() + p.br()) / 2) <=
             options_.max_box_error_fraction * std::max(p.width, p.height) &&
         std::abs(m.width / p.width - 1) <= options_.max_size_error &&
         std::abs(m.height / p.height - 1) <= options_.max_size_error;
}

}  // namespace drogue
