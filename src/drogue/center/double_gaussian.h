// The double Gaussian of the paper's stage 2 (section 2.2): a depth profile taken along a
// midline of the ROI's depth map crosses the ring cone twice, once on each side of the
// center, and is modelled as the sum of two Gaussians (one per side of the ring), fitted by
// non-linear least squares (Ceres, Levenberg-Marquardt).
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace drogue {

// value(x) = amplitude1 * exp(-(x - mean1)^2 / (2 sigma1^2))
//          + amplitude2 * exp(-(x - mean2)^2 / (2 sigma2^2)) + offset,  with mean1 < mean2.
// x and the means/sigmas are in the profile's position unit (depth-map cells), amplitudes
// and offset in its value unit (mm of depth).
struct DoubleGaussian {
  double amplitude1 = 0, mean1 = 0, sigma1 = 1;
  double amplitude2 = 0, mean2 = 0, sigma2 = 1;
  double offset = 0;
  double operator()(double x) const;
};

enum class RobustLoss { kNone, kHuber, kCauchy };

struct DoubleGaussianFitOptions {
  // Minimum number of foreground samples (above 10% of the profile's maximum, measured
  // from the baseline: 0, or the minimum value when fit_offset) to attempt a fit, count.
  int min_points = 8;
  // Loss applied to each residual, and its scale (value unit, mm): residuals beyond the
  // scale are down-weighted. Ignored for kNone.
  RobustLoss loss = RobustLoss::kNone;
  double loss_scale = 1.0;
  // Levenberg-Marquardt iteration limit, count.
  int max_iterations = 200;
  // Fit a constant offset too; off by default because the profile is 0 outside the ring.
  bool fit_offset = false;
  // The peaks count as separated when mean2 - mean1 >= min_separation * (sigma1 + sigma2),
  // dimensionless. 1.0 is where the sum of two equal Gaussians stops being unimodal.
  double min_separation = 1.0;
  void Check() const;
};

struct DoubleGaussianFitResult {
  bool success = false;
  std::string message;
  DoubleGaussian model;       // the fit (also the initial guess when the fit failed late)
  double rms_residual = 0;    // root mean square of the residuals, value unit
  int num_points = 0;         // samples used (all of them, zeros included)
  int iterations = 0;         // Levenberg-Marquardt steps taken
  // Standard deviation of each parameter of `model`, from ceres::Covariance scaled by the
  // residual variance (sum of squares / (num_points - num_parameters)); offset is 0 when
  // it is not fitted.
  DoubleGaussian stddev;
};

// Fits a DoubleGaussian to `samples` (x = position along the midline, y = value; zero
// samples included: they pin the tails). Initialization: the foreground samples are split at
// their largest gap (or at their median x when no gap stands out) and each side's weighted
// moments give mean, sigma and amplitude. Expected failures come back as success = false:
// too few (foreground) points, every point on one side, no convergence, non-positive amplitude, a peak
// narrower than half the mean sample spacing, peaks not separated, non-finite result or
// covariance.
DoubleGaussianFitResult FitDoubleGaussian(const DoubleGaussianFitOptions& options,
                                          const std::vector<cv::Point2d>& samples);

}  // namespace drogue
