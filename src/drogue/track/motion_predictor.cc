#include "drogue/track/motion_predictor.h"

#include <algorithm>
#include <cmath>

#include "drogue/util/error.h"

namespace drogue {

void MotionPredictorOptions::Check() const {
  CheckInput(std::isfinite(max_center_error_fraction) && max_center_error_fraction >= 0,
             "MotionPredictorOptions.max_center_error_fraction must be >= 0");
  CheckInput(std::isfinite(max_size_error) && max_size_error >= 0,
             "MotionPredictorOptions.max_size_error must be >= 0");
}

MotionPredictor::MotionPredictor(const MotionPredictorOptions& options) : options_(options) {
  options_.Check();
}

void MotionPredictor::Measure(const MotionPrediction& measured) {
  before_last_ = last_;
  last_ = measured;
}

void MotionPredictor::Reset() {
  last_.reset();
  before_last_.reset();
}

std::optional<MotionPrediction> MotionPredictor::Predict() const {
  if (!before_last_) return std::nullopt;
  const cv::Rect2d& a = before_last_->box_full_px;
  const cv::Rect2d& b = last_->box_full_px;
  MotionPrediction next;
  next.center_px = 2 * last_->center_px - before_last_->center_px;
  next.depth_mm = 2 * last_->depth_mm - before_last_->depth_mm;
  if (!(next.depth_mm > 0)) return std::nullopt;
  const double scale = last_->depth_mm / next.depth_mm;
  const cv::Point2d box_center = 2 * (b.tl() + b.br()) / 2 - (a.tl() + a.br()) / 2;
  next.box_full_px = cv::Rect2d(box_center.x - scale * b.width / 2,
                                box_center.y - scale * b.height / 2, scale * b.width,
                                scale * b.height);
  return next;
}

bool MotionPredictor::Confirms(const MotionPrediction& prediction,
                               const cv::Point2d& measured_center_px,
                               const std::optional<cv::Rect2d>& measured_box_full_px) const {
  const cv::Rect2d& p = prediction.box_full_px;
  if (cv::norm(measured_center_px - prediction.center_px) >
      options_.max_center_error_fraction * std::max(p.width, p.height))
    return false;
  if (!measured_box_full_px) return true;
  return std::abs(measured_box_full_px->width / p.width - 1) <= options_.max_size_error &&
         std::abs(measured_box_full_px->height / p.height - 1) <= options_.max_size_error;
}

}  // namespace drogue
