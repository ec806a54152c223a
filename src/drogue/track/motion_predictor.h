// Tracking by measurement (beyond the paper's stage 1): the drogue's center point and depth
// measured by stages 2-3 in the last three frames predict the next frame's at constant
// acceleration (two frames: constant velocity); the box is the last measured one moved
// with the center point and scaled by the inverse depth (a pinhole image). The center point
// (the hole's, sigma a few hundredths of a pixel) is far better measured than the box, so
// it carries the motion. When stages 2-3 find the drogue in the predicted box where the
// prediction said, the prediction is confirmed and KCF need not run that frame
// (pipeline/stage_one.h). Boxes and points are in raw left full-resolution pixels, as in
// track/tracker.h.
#pragma once

#include <deque>
#include <optional>

#include <opencv2/core.hpp>

namespace drogue {

struct MotionPredictorOptions {
  // A measurement confirms a prediction when its center point is at most this far from the
  // predicted one, fraction of the predicted box's larger side (an ROI placed a few percent
  // off biases the outline fit of stereo-model, and the biased box would confirm itself) ...
  double max_center_error_fraction = 0.01;
  // ... and its box (when measured) has its center at most this far from the predicted
  // box's, same unit (the outline box is noisier than the center point) ...
  double max_box_error_fraction = 0.03;
  // ... and differs from the predicted box in width and height by at most this, relative.
  double max_size_error = 0.05;

  void Check() const;
};

struct MotionPrediction {
  cv::Rect2d box_full_px;    // the box around the drogue
  cv::Point2d center_px;     // the drogue's center point
  double depth_mm = 0;       // the depth of the drogue's center, mm
  bool box_is_outline = false;  // the box is (moved from) a measured outline, not a tracked box
};

class MotionPredictor {
 public:
  // Throws InputError naming the field for bad options.
  explicit MotionPredictor(const MotionPredictorOptions& options);

  // The drogue's box, center point and depth measured in this frame (the frame after the
  // last Measure).
  void Measure(const MotionPrediction& measured);
  // A frame without a measurement: the next prediction needs new ones.
  void Reset();
  // Whether there is a measurement since the last Reset.
  bool HasHistory() const { return !history_.empty(); }
  // The next frame's box, center and depth (see above); none without two measurements since
  // the last Reset (no velocity yet), or when the predicted depth is not positive.
  std::optional<MotionPrediction> Predict() const;
  // Whether a measured center point and (when measured) box confirm `prediction` (the
  // options' tolerances).
  bool Confirms(const MotionPrediction& prediction, const cv::Point2d& measured_center_px,
                const std::optional<cv::Rect2d>& measured_box_full_px) const;

 private:
  MotionPredictorOptions options_;
  std::deque<MotionPrediction> history_;  // the last three measurements, oldest first
};

}  // namespace drogue
