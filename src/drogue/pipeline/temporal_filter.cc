#include "drogue/pipeline/temporal_filter.h"

#include <cmath>

#include "drogue/util/error.h"

namespace drogue {
namespace {
constexpr int kState = 12, kMeasure = 6;
}  // namespace

void TemporalFilterOptions::Check() const {
  CheckInput(measurement_sigma_mm > 0 && acceleration_sigma_mm > 0 && initial_velocity_sigma_mm > 0 &&
                 axis_measurement_sigma > 0 && axis_acceleration_sigma > 0,
             "filter: the sigmas must be positive");
  CheckInput(gate_sigma > 0, "filter: gate_sigma must be positive");
  CheckInput(max_rejections >= 1 && max_gap_frames >= 1,
             "filter: max_rejections and max_gap_frames must be at least 1");
}

TemporalFilter::TemporalFilter(const TemporalFilterOptions& options)
    : options_(options), kalman_(kState, kMeasure, 0, CV_64F) {
  options_.Check();
  // Blocks: [center(3) velocity(3) axis(3) axis velocity(3)]; measured: center, axis.
  kalman_.measurementMatrix = cv::Mat::zeros(kMeasure, kState, CV_64F);
  for (int i = 0; i < 3; ++i) {
    kalman_.measurementMatrix.at<double>(i, i) = 1;
    kalman_.measurementMatrix.at<double>(3 + i, 6 + i) = 1;
  }
  kalman_.measurementNoiseCov = cv::Mat::zeros(kMeasure, kMeasure, CV_64F);
  for (int i = 0; i < 3; ++i) {
    kalman_.measurementNoiseCov.at<double>(i, i) = std::pow(options_.measurement_sigma_mm, 2);
    kalman_.measurementNoiseCov.at<double>(3 + i, 3 + i) = std::pow(options_.axis_measurement_sigma, 2);
  }
}

void TemporalFilter::Restart(const cv::Point3d& center, const cv::Vec3d& axis) {
  kalman_.statePost = cv::Mat::zeros(kState, 1, CV_64F);
  const double values[6] = {center.x, center.y, center.z, axis[0], axis[1], axis[2]};
  for (int i = 0; i < 3; ++i) {
    kalman_.statePost.at<double>(i) = values[i];
    kalman_.statePost.at<double>(6 + i) = values[3 + i];
  }
  // Known position, unknown velocity.
  kalman_.errorCovPost = cv::Mat::zeros(kState, kState, CV_64F);
  for (int i = 0; i < 3; ++i) {
    kalman_.errorCovPost.at<double>(i, i) = std::pow(options_.measurement_sigma_mm, 2);
    kalman_.errorCovPost.at<double>(3 + i, 3 + i) = std::pow(options_.initial_velocity_sigma_mm, 2);
    kalman_.errorCovPost.at<double>(6 + i, 6 + i) = std::pow(options_.axis_measurement_sigma, 2);
    kalman_.errorCovPost.at<double>(9 + i, 9 + i) = std::pow(10 * options_.axis_acceleration_sigma, 2);
  }
  rejections_ = 0;
}

FilteredState TemporalFilter::Update(int frame, const cv::Point3d& center_in_left_mm,
                                     const cv::Vec3d& axis_in_left) {
  const int gap = last_frame_ ? frame - *last_frame_ : 0;
  if (!last_frame_ || gap <= 0 || gap > options_.max_gap_frames + 1) {
    Restart(center_in_left_mm, axis_in_left);
    last_frame_ = frame;
    return {center_in_left_mm, axis_in_left, true};
  }
  last_frame_ = frame;
  // Constant velocity over `gap` frames; white acceleration noise (discrete, per frame).
  const double dt = gap;
  kalman_.transitionMatrix = cv::Mat::eye(kState, kState, CV_64F);
  kalman_.processNoiseCov = cv::Mat::zeros(kState, kState, CV_64F);
  for (int block : {0, 6}) {
    const double q = std::pow(block == 0 ? options_.acceleration_sigma_mm
                                         : options_.axis_acceleration_sigma, 2);
    for (int i = 0; i < 3; ++i) {
      const int p = block + i, v = block + 3 + i;
      kalman_.transitionMatrix.at<double>(p, v) = dt;
      kalman_.processNoiseCov.at<double>(p, p) = q * dt * dt * dt / 3;
      kalman_.processNoiseCov.at<double>(p, v) = q * dt * dt / 2;
      kalman_.processNoiseCov.at<double>(v, p) = q * dt * dt / 2;
      kalman_.processNoiseCov.at<double>(v, v) = q * dt;
    }
  }
  kalman_.predict();
  const cv::Mat measurement = (cv::Mat_<double>(kMeasure, 1) << center_in_left_mm.x,
                               center_in_left_mm.y, center_in_left_mm.z, axis_in_left[0],
                               axis_in_left[1], axis_in_left[2]);
  // Gate on the center: innovation covariance S = H P H^T + R, its 3x3 center block.
  const cv::Mat innovation = measurement - kalman_.measurementMatrix * kalman_.statePre;
  const cv::Mat S = kalman_.measurementMatrix * kalman_.errorCovPre * kalman_.measurementMatrix.t() +
                    kalman_.measurementNoiseCov;
  const cv::Mat center_innovation = innovation.rowRange(0, 3);
  const double mahalanobis2 =
      cv::Mat(center_innovation.t() * S(cv::Rect(0, 0, 3, 3)).inv() * center_innovation).at<double>(0);
  if (mahalanobis2 > options_.gate_sigma * options_.gate_sigma) {
    if (++rejections_ >= options_.max_rejections) {
      Restart(center_in_left_mm, axis_in_left);
      return {center_in_left_mm, axis_in_left, true};
    }
    // Keep the prediction as the state; the frame reports its own measurement.
    kalman_.statePost = kalman_.statePre.clone();
    kalman_.errorCovPost = kalman_.errorCovPre.clone();
    return {center_in_left_mm, axis_in_left, false};
  }
  rejections_ = 0;
  const cv::Mat& state = kalman_.correct(measurement);
  cv::Vec3d axis(state.at<double>(6), state.at<double>(7), state.at<double>(8));
  axis = cv::normalize(axis);
  return {{state.at<double>(0), state.at<double>(1), state.at<double>(2)}, axis, true};
}

}  // namespace drogue
