// Tracking by measurement (beyond the paper's stage 1): the drogue's box, center point and
// depth measured by stages 2-3 in the last two frames predict the next frame's, at
// constant velocity (of the box's center and the center point in the image, and of the
// depth); the box's size scales with the inverse depth (a pinhole image). When stages 2-3 find the drogue in the predicted box where the prediction said,
// the prediction is confirmed and KCF need not run that frame (pipeline/stage_one.h).
// Boxes and points are in raw left full-resolution pixels, as in track/tracker.h.
#pragma once

#include <optional>

#include <opencv2/core.hpp>

namespace drogue {

struct MotionPredictorOptions {
  // A measurement confirms a prediction when its center point is at most this far from the
  // predicted one, fraction of the predicted box's larger side ...
  double max_center_error_fraction = 0.01;
  // ... and its box (when one is measured) differs from the predicted one in width and
  // height by at most this, relative.
  double max_size_error = 0.05;

  void Check() const;
};

struct MotionPrediction {
  cv::Rect2d box_full_px;    // the box around the drogue
  cv::Point2d center_px;     // the drogue's center point
  double depth_mm = 0;       // the depth of the drogue's center, mm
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
  bool HasHistory() const { return last_.has_value(); }
  // The next frame's box, center and depth: the last measurement moved by its change since
  // the one before, the box's size by the ratio of the last to the predicted depth; none
  // without two measurements (no velocity yet), or when the predicted depth is not positive.
  std::optional<MotionPrediction> Predict() const;
  // Whether a measured center point and (when measured) box confirm `prediction` (the
  // options' tolerances).
  bool Confirms(const MotionPrediction& prediction, const cv::Point2d& measured_center_px,
                const std::optional<cv::Rect2d>& measured_box_full_px) const;

 private:
  MotionPredictorOptions options_;
  std::optional<MotionPrediction> last_, before_last_;
};

}  // namespace drogue
