// Temporal filtering of the 3D center and axis over a sequence (`drogue track --filter
// kalman`): a constant-velocity Kalman filter (cv::KalmanFilter) on the center (mm) and
// on the axis (unit vector, renormalized), with outlier gating.
//
// State: center, center velocity, axis, axis velocity (12), per frame step. A measurement
// whose center innovation has a Mahalanobis distance above gate_sigma is rejected (the
// frame keeps the measured value but is reported as an outlier of the filter); after
// max_rejections consecutive rejections, or a lost frame gap longer than max_gap_frames,
// the filter restarts from the next measurement. Lost frames stay lost: the filter never
// makes up a center for a frame without a measurement.
#pragma once

#include <optional>

#include <opencv2/core.hpp>
#include <opencv2/video/tracking.hpp>

namespace drogue {

struct TemporalFilterOptions {
  double measurement_sigma_mm = 0.3;   // 1-sigma noise of a measured center, mm
  double acceleration_sigma_mm = 3.0;  // 1-sigma velocity change per frame, mm/frame
  double initial_velocity_sigma_mm = 100;  // 1-sigma of the unknown velocity at a start, mm/frame
  double axis_measurement_sigma = 0.01;   // of a measured axis component, unitless
  double axis_acceleration_sigma = 0.002; // per frame, unitless
  double gate_sigma = 4.0;             // Mahalanobis gate of the center innovation
  int max_rejections = 3;              // consecutive rejections before a restart, count
  int max_gap_frames = 5;              // longest run of lost frames kept, count

  void Check() const;
};

struct FilteredState {
  cv::Point3d center_in_left_mm;
  cv::Vec3d axis_in_left;
  bool accepted = true;  // the measurement passed the gate
};

class TemporalFilter {
 public:
  explicit TemporalFilter(const TemporalFilterOptions& options);
  // Feeds the measurement of frame `frame`; returns the filtered center and axis.
  FilteredState Update(int frame, const cv::Point3d& center_in_left_mm,
                       const cv::Vec3d& axis_in_left);

 private:
  void Restart(const cv::Point3d& center, const cv::Vec3d& axis);

  TemporalFilterOptions options_;
  cv::KalmanFilter kalman_;
  std::optional<int> last_frame_;
  int rejections_ = 0;
};

}  // namespace drogue
