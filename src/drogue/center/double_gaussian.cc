#include "drogue/center/double_gaussian.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>

#include <ceres/ceres.h>

#include "drogue/util/error.h"

namespace drogue {
namespace {

constexpr int kNumShapeParameters = 6;  // a1, m1, log s1, a2, m2, log s2
// Foreground samples are above this fraction of the maximum over the baseline: low enough to
// keep a peak 5x lower than the other, high enough to leave out noise in the tails.
constexpr double kForegroundFraction = 0.1;

// One residual per sample; sigmas are log-parametrized so they stay positive without bounds.
struct SampleResidual {
  double x, y;
  template <typename T>
  bool operator()(const T* shape, const T* offset, T* residual) const {
    const T d1 = (x - shape[1]) / exp(shape[2]);
    const T d2 = (x - shape[4]) / exp(shape[5]);
    residual[0] = shape[0] * exp(-0.5 * d1 * d1) + shape[3] * exp(-0.5 * d2 * d2) + offset[0] - y;
    return true;
  }
};

// Robust initial guess for one side's Gaussian from its foreground samples (sorted by x):
// mean at the weighted median, sigma from the weighted interquartile range (IQR = 1.349
// sigma for a Gaussian), amplitude the value at the median. Quantiles rather than moments
// so that a stray sample does not drag the start.
void InitializeSide(const std::vector<cv::Point2d>& side, double baseline, double min_sigma,
                    double* amplitude, double* mean, double* sigma) {
  double total = 0;
  for (const auto& s : side) total += s.y - baseline;
  auto quantile = [&](double q) {
    double cumulative = 0;
    for (const auto& s : side) {
      cumulative += s.y - baseline;
      if (cumulative >= q * total) return s;
    }
    return side.back();
  };
  const cv::Point2d median = quantile(0.5);
  *mean = median.x;
  *amplitude = median.y - baseline;
  *sigma = std::max((quantile(0.75).x - quantile(0.25).x) / 1.349, min_sigma);
}

DoubleGaussianFitResult Fail(DoubleGaussianFitResult result, const std::string& message) {
  result.success = false;
  result.message = message;
  return result;
}

// The profile's two sides: its foreground samples (above kForegroundFraction of the maximum
// over the baseline), sorted by x and split at the largest gap among the middle 60% of them
// (so that a stray sample at either end is not split off) if it stands out (twice the median
// gap), else at the median; nullopt with `why` when there are too few or one side is empty.
struct Sides {
  double baseline = 0;
  std::vector<cv::Point2d> left, right;
};

std::optional<Sides> SplitIntoSides(const DoubleGaussianFitOptions& options,
                                    const std::vector<cv::Point2d>& samples, std::string& why) {
  Sides sides;
  double max_value = samples[0].y;
  if (options.fit_offset) sides.baseline = samples[0].y;
  for (const auto& s : samples) {
    max_value = std::max(max_value, s.y);
    if (options.fit_offset) sides.baseline = std::min(sides.baseline, s.y);
  }
  const double threshold = sides.baseline + kForegroundFraction * (max_value - sides.baseline);
  std::vector<cv::Point2d> foreground;
  for (const auto& s : samples) {
    if (s.y > threshold) foreground.push_back(s);
  }
  if (static_cast<int>(foreground.size()) < options.min_points) {
    why = "too few foreground points";
    return std::nullopt;
  }
  std::sort(foreground.begin(), foreground.end(),
            [](const cv::Point2d& a, const cv::Point2d& b) { return a.x < b.x; });
  std::vector<double> gaps;
  for (size_t i = 1; i < foreground.size(); ++i) gaps.push_back(foreground[i].x - foreground[i - 1].x);
  std::vector<double> sorted_gaps = gaps;
  std::nth_element(sorted_gaps.begin(), sorted_gaps.begin() + sorted_gaps.size() / 2,
                   sorted_gaps.end());
  const double median_gap = sorted_gaps[sorted_gaps.size() / 2];
  const size_t n = foreground.size();
  size_t largest = n / 2 - 1;  // gap i lies between foreground[i] and foreground[i + 1]
  for (size_t i = n / 5; i < n - 1 - n / 5; ++i) {
    if (gaps[i] > gaps[largest]) largest = i;
  }
  if (!(gaps[largest] > 2 * median_gap)) largest = n / 2 - 1;
  const double split = 0.5 * (foreground[largest].x + foreground[largest + 1].x);
  for (const auto& s : foreground) (s.x < split ? sides.left : sides.right).push_back(s);
  if (sides.left.empty() || sides.right.empty()) {
    why = "all points on one side";
    return std::nullopt;
  }
  return sides;
}

// result.stddev from Ceres's covariance of the solved `problem` scaled by
// `residual_variance` (`swapped`: the solver's peaks are in the other order); an empty
// string, or why there is none.
std::string SetStandardDeviations(const DoubleGaussianFitOptions& options, ceres::Problem& problem,
                                  const double* shape, const double* offset, bool swapped,
                                  double residual_variance, DoubleGaussianFitResult& result) {
  ceres::Covariance::Options covariance_options;
  covariance_options.algorithm_type = ceres::DENSE_SVD;
  ceres::Covariance covariance(covariance_options);
  std::vector<std::pair<const double*, const double*>> blocks = {{shape, shape}};
  if (options.fit_offset) blocks.push_back({offset, offset});
  if (!covariance.Compute(blocks, &problem)) return "covariance rank-deficient";
  double shape_covariance[kNumShapeParameters * kNumShapeParameters];
  covariance.GetCovarianceBlock(shape, shape, shape_covariance);
  auto stddev = [&](int i) {
    return std::sqrt(std::max(0.0, shape_covariance[i * kNumShapeParameters + i] * residual_variance));
  };
  DoubleGaussian& sd = result.stddev;
  // d sigma = sigma * d log(sigma), in the solver's (unswapped) order.
  sd = {stddev(0), stddev(1), std::exp(shape[2]) * stddev(2),
        stddev(3), stddev(4), std::exp(shape[5]) * stddev(5), 0};
  if (swapped) {
    std::swap(sd.amplitude1, sd.amplitude2);
    std::swap(sd.mean1, sd.mean2);
    std::swap(sd.sigma1, sd.sigma2);
  }
  if (options.fit_offset) {
    double offset_variance = 0;
    covariance.GetCovarianceBlock(offset, offset, &offset_variance);
    sd.offset = std::sqrt(std::max(0.0, offset_variance * residual_variance));
  }
  const double deviations[] = {sd.amplitude1, sd.mean1, sd.sigma1, sd.amplitude2, sd.mean2, sd.sigma2, sd.offset};
  for (double v : deviations) {
    if (!std::isfinite(v)) return "non-finite covariance";
  }
  return "";
}

}  // namespace

double DoubleGaussian::operator()(double x) const {
  const double d1 = (x - mean1) / sigma1;
  const double d2 = (x - mean2) / sigma2;
  return amplitude1 * std::exp(-0.5 * d1 * d1) + amplitude2 * std::exp(-0.5 * d2 * d2) + offset;
}

void DoubleGaussianFitOptions::Check() const {
  CheckInput(min_points >= 2, "DoubleGaussianFitOptions.min_points must be >= 2");
  CheckInput(std::isfinite(loss_scale) && loss_scale > 0,
             "DoubleGaussianFitOptions.loss_scale must be positive");
  CheckInput(max_iterations >= 1, "DoubleGaussianFitOptions.max_iterations must be >= 1");
  CheckInput(std::isfinite(min_separation) && min_separation >= 0,
             "DoubleGaussianFitOptions.min_separation must be >= 0");
}

DoubleGaussianFitResult FitDoubleGaussian(const DoubleGaussianFitOptions& options,
                                          const std::vector<cv::Point2d>& samples) {
  options.Check();
  DoubleGaussianFitResult result;
  result.num_points = static_cast<int>(samples.size());
  const int num_parameters = kNumShapeParameters + (options.fit_offset ? 1 : 0);
  if (result.num_points <= num_parameters) return Fail(result, "too few samples");
  for (const auto& s : samples) {
    if (!std::isfinite(s.x) || !std::isfinite(s.y)) return Fail(result, "non-finite sample");
  }

  std::string why;
  const std::optional<Sides> sides = SplitIntoSides(options, samples, why);
  if (!sides) return Fail(result, why);
  const double baseline = sides->baseline;

  DoubleGaussian& m = result.model;
  // Half the mean sample spacing: a narrower peak fits a single sample, not a side of the ring.
  double min_x = samples[0].x, max_x = samples[0].x;
  for (const auto& s : samples) {
    min_x = std::min(min_x, s.x);
    max_x = std::max(max_x, s.x);
  }
  const double min_sigma = 0.5 * (max_x - min_x) / (samples.size() - 1);
  InitializeSide(sides->left, baseline, min_sigma, &m.amplitude1, &m.mean1, &m.sigma1);
  InitializeSide(sides->right, baseline, min_sigma, &m.amplitude2, &m.mean2, &m.sigma2);
  m.offset = baseline;

  double shape[kNumShapeParameters] = {m.amplitude1, m.mean1, std::log(m.sigma1),
                                       m.amplitude2, m.mean2, std::log(m.sigma2)};
  double offset[1] = {m.offset};
  ceres::Problem problem;
  ceres::LossFunction* loss = nullptr;  // owned by the problem (shared by all residuals)
  if (options.loss == RobustLoss::kHuber) loss = new ceres::HuberLoss(options.loss_scale);
  if (options.loss == RobustLoss::kCauchy) loss = new ceres::CauchyLoss(options.loss_scale);
  for (const auto& s : samples) {
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<SampleResidual, 1, kNumShapeParameters, 1>(
            new SampleResidual{s.x, s.y}),
        loss, shape, offset);
  }
  if (!options.fit_offset) problem.SetParameterBlockConstant(offset);

  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = ceres::DENSE_QR;
  solver_options.max_num_iterations = options.max_iterations;
  solver_options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options, &problem, &summary);
  result.iterations = summary.num_successful_steps + summary.num_unsuccessful_steps;
  if (summary.termination_type != ceres::CONVERGENCE) {
    return Fail(result, "no convergence: " + summary.message);
  }

  m = {shape[0], shape[1], std::exp(shape[2]), shape[3], shape[4], std::exp(shape[5]), offset[0]};
  const bool swapped = m.mean1 > m.mean2;
  if (swapped) {
    std::swap(m.amplitude1, m.amplitude2);
    std::swap(m.mean1, m.mean2);
    std::swap(m.sigma1, m.sigma2);
  }
  const double values[] = {m.amplitude1, m.mean1, m.sigma1, m.amplitude2, m.mean2, m.sigma2, m.offset};
  for (double v : values) {
    if (!std::isfinite(v)) return Fail(result, "non-finite fit");
  }
  double sum_squares = 0;
  for (const auto& s : samples) sum_squares += (m(s.x) - s.y) * (m(s.x) - s.y);
  result.rms_residual = std::sqrt(sum_squares / samples.size());
  if (m.amplitude1 <= 0 || m.amplitude2 <= 0) return Fail(result, "non-positive amplitude");
  if (std::min(m.sigma1, m.sigma2) < min_sigma) return Fail(result, "peak narrower than the sampling");
  if (m.mean2 - m.mean1 < options.min_separation * (m.sigma1 + m.sigma2)) {
    return Fail(result, "peaks not separated");
  }

  const double residual_variance = sum_squares / (samples.size() - num_parameters);
  why = SetStandardDeviations(options, problem, shape, offset, swapped, residual_variance, result);
  if (!why.empty()) return Fail(result, why);
  result.success = true;
  result.message = "ok";
  return result;
}

}  // namespace drogue
