#include "drogue/center/circle_fit_3d.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace drogue {
namespace {

// Exact edge points: with Ceres run to convergence (parameter steps down to 1e-15 of their
// norm) the fit is the circle to rounding.
constexpr double kExactTolerance = 1e-9;
// Monte Carlo: kTrials fits give each sample sigma to 1/sqrt(2 kTrials) = 3.5% (1 sigma), so a
// correct covariance lies within kSigmaTolerance of the sample's with > 5 sigma to spare, and a
// covariance off by more than ~30% fails.
constexpr int kTrials = 400;
constexpr double kSigmaTolerance = 0.2;

// A rectified pair like PaperRig's at its own size.
Rectification TestRectification() {
  Rectification rect;
  rect.focal_px = 2800;
  rect.cx_px = 967.5;
  rect.cy_px = 727.5;
  rect.baseline_mm = 234;
  return rect;
}

CircleFit3d TiltedCircle(double radius_mm) {
  CircleFit3d circle;
  circle.center_rect_mm = {60, -40, 2100};
  circle.normal_rect = cv::normalize(cv::Vec3d(0.15, -0.1, 1));
  circle.radius_mm = radius_mm;
  return circle;
}

// Edge points of `circle` in both rectified images, count per image, with Gaussian noise of
// `sigma_px` on each coordinate (none for 0).
struct EdgePoints {
  std::vector<cv::Point2d> left_px, right_px;
};

// With `smoothing` > 1 each image's noise is the mean of that many neighbours' independent
// draws around the circle (then scaled back to `sigma_px`): errors shared by neighbouring
// edge points, as blur and shading make them.
EdgePoints Project(const Rectification& rect, const CircleFit3d& circle, int count,
                   double sigma_px, std::mt19937& rng, int smoothing = 1) {
  std::normal_distribution<double> noise(0, 1);
  EdgePoints points;
  for (auto& [image, origin] : {std::pair(&points.left_px, cv::Vec3d(0, 0, 0)),
                                std::pair(&points.right_px, cv::Vec3d(rect.baseline_mm, 0, 0))}) {
    std::vector<cv::Point2d> draws(count);
    for (cv::Point2d& d : draws) d = {noise(rng), noise(rng)};
    const std::vector<cv::Vec3d> circle_points = CirclePoints(circle, count);
    for (int i = 0; i < count; ++i) {
      cv::Point2d shared(0, 0);
      for (int j = 0; j < smoothing; ++j) shared += draws[(i + j) % count];
      image->push_back(ProjectRectified(rect, origin, circle_points[i]) +
                       sigma_px / std::sqrt(smoothing) * shared);
    }
  }
  return points;
}

TEST(CircleFit3d, RecoversAKnownTiltedCircleFromExactEdgePoints) {
  const Rectification rect = TestRectification();
  const CircleFit3d truth = TiltedCircle(30);
  std::mt19937 rng(1);
  const EdgePoints points = Project(rect, truth, 90, 0, rng);
  // Started as the stereo model starts it: a few mm off, facing the cameras.
  CircleFit3dOptions options;
  options.parameter_tolerance = 1e-15;
  const CircleFit3d fit = FitCircle3d(options, rect, points.left_px, points.right_px,
                                      truth.center_rect_mm + cv::Vec3d(3, -2, 40), 26);
  ASSERT_TRUE(fit.success) << fit.message;
  EXPECT_LT(cv::norm(fit.center_rect_mm - truth.center_rect_mm), kExactTolerance);
  EXPECT_LT(cv::norm(fit.normal_rect - truth.normal_rect), kExactTolerance);
  EXPECT_NEAR(fit.radius_mm, truth.radius_mm, kExactTolerance);
  EXPECT_EQ(fit.num_inliers, 180);
  EXPECT_LT(fit.rms_px, kExactTolerance);
}

// Over kTrials fits to noisy edge points (Project with `smoothing`), the predicted spread
// of the center and the normal against the sample's; the mean residual_correlation.
double ExpectPredictedSpread(int smoothing) {
  const Rectification rect = TestRectification();
  const CircleFit3d truth = TiltedCircle(100);
  constexpr double kNoisePx = 0.2;
  std::mt19937 rng(42);
  cv::Vec3d sum_squares_mm2(0, 0, 0), predicted_mm2(0, 0, 0);
  cv::Matx33d normal_scatter = cv::Matx33d::zeros();
  double predicted_normal_deg2 = 0, correlation = 0;
  for (int trial = 0; trial < kTrials; ++trial) {
    const EdgePoints points = Project(rect, truth, 90, kNoisePx, rng, smoothing);
    const CircleFit3d fit = FitCircle3d(CircleFit3dOptions{}, rect, points.left_px,
                                        points.right_px,
                                        truth.center_rect_mm + cv::Vec3d(3, -2, 40), 90);
    EXPECT_TRUE(fit.success) << fit.message;
    if (!fit.success) return 0;
    const cv::Vec3d error = fit.center_rect_mm - truth.center_rect_mm;
    const cv::Vec3d normal_error = fit.normal_rect - truth.normal_rect;
    normal_scatter += normal_error * normal_error.t();
    predicted_normal_deg2 += fit.normal_sigma_deg * fit.normal_sigma_deg;
    correlation += fit.residual_correlation / kTrials;
    for (int i = 0; i < 3; ++i) {
      sum_squares_mm2[i] += error[i] * error[i];
      predicted_mm2[i] += fit.center_covariance_mm2(i, i);
    }
  }
  for (int i = 0; i < 3; ++i) {
    const double sample = std::sqrt(sum_squares_mm2[i] / kTrials);
    const double predicted = std::sqrt(predicted_mm2[i] / kTrials);
    EXPECT_NEAR(predicted / sample, 1.0, kSigmaTolerance) << "axis " << i;
  }
  cv::Vec3d eigenvalues;
  cv::eigen(normal_scatter * (1.0 / kTrials), eigenvalues);
  const double sample_normal_deg = std::sqrt(eigenvalues[0]) * 180 / CV_PI;
  EXPECT_NEAR(std::sqrt(predicted_normal_deg2 / kTrials) / sample_normal_deg, 1.0,
              kSigmaTolerance);
  return correlation;
}

TEST(CircleFit3d, PredictsTheSpreadOfItsCenterAndNormalUnderNoise) {
  // Independent errors: residual_correlation is 1 but for the noise of its estimate, which
  // its floor at 1 turns into a small excess.
  const double correlation = ExpectPredictedSpread(1);
  EXPECT_GE(correlation, 1.0);
  EXPECT_LT(correlation, 1.3);
}

TEST(CircleFit3d, PredictsTheSpreadOfItsCenterUnderErrorsSharedByNeighbours) {
  // Each error shared by 5 neighbours: the residuals' variance alone would predict a spread
  // sqrt(5) too small. residual_correlation is 5 times the smoothing's power at the harmonics
  // 3 to 6 of 90 points (0.92 to 0.69, 4.0) over the variance the fit leaves, which lacks the
  // harmonics 0 to 2 and their larger share: about 4.5.
  EXPECT_NEAR(ExpectPredictedSpread(5), 4.5, 0.6);
}

TEST(CircleFit3d, MeasuresTheVerticalDisagreementOfTheImages) {
  // Exact points agree; the right image's moved down 0.3 px leaves the circle between the
  // two, the left image's points 0.15 px above it and the right's 0.15 px below; moved
  // sideways, it is a depth, which the circle explains.
  const Rectification rect = TestRectification();
  const CircleFit3d truth = TiltedCircle(30);
  std::mt19937 rng(3);
  const EdgePoints exact = Project(rect, truth, 90, 0, rng);
  const auto disagreement = [&](const cv::Point2d& right_shift_px) {
    std::vector<cv::Point2d> right = exact.right_px;
    for (cv::Point2d& q : right) q += right_shift_px;
    CircleFit3dOptions options;
    options.parameter_tolerance = 1e-15;
    const CircleFit3d fit = FitCircle3d(options, rect, exact.left_px, right,
                                        truth.center_rect_mm + cv::Vec3d(3, -2, 40), 26);
    EXPECT_TRUE(fit.success) << fit.message;
    return fit.vertical_disagreement_px;
  };
  EXPECT_NEAR(disagreement({0, 0}), 0, kExactTolerance);
  EXPECT_NEAR(disagreement({0, 0.3}), -0.3, 0.01);
  EXPECT_NEAR(disagreement({0.3, 0}), 0, 0.01);
}

double AngleDeg(const cv::Vec3d& a, const cv::Vec3d& b) {
  return std::acos(std::min(1.0, std::abs(a.dot(b)) / (cv::norm(a) * cv::norm(b)))) * 180 / CV_PI;
}

TEST(CircleFit3d, HeldCoaxialWithAPointPutsItsCenterOnThatPointsAxis) {
  // A drogue's rim (300 mm, tilted ~10 deg) and the coupling's center 120 mm behind it on
  // its axis. Exact edge points and the exact point: the circle to rounding. The point moved
  // 1 mm across the axis: the circle's center stays on the axis through the point (the
  // constraint is nearly hard), so the normal turns toward it by about atan(1 / 120).
  const Rectification rect = TestRectification();
  const CircleFit3d truth = TiltedCircle(300);
  const cv::Vec3d hole_center = truth.center_rect_mm + 120 * truth.normal_rect;
  std::mt19937 rng(7);
  const EdgePoints points = Project(rect, truth, 120, 0, rng);
  const cv::Vec3d start = truth.center_rect_mm + cv::Vec3d(5, -5, 60);
  CircleFit3dOptions options;
  options.parameter_tolerance = 1e-15;
  const CircleFit3d fit =
      FitCircle3d(options, rect, points.left_px, points.right_px, start, 280, hole_center);
  ASSERT_TRUE(fit.success) << fit.message;
  EXPECT_LT(cv::norm(fit.center_rect_mm - truth.center_rect_mm), 1e-6);
  EXPECT_LT(cv::norm(fit.normal_rect - truth.normal_rect), 1e-9);

  const cv::Vec3d across = cv::normalize(truth.normal_rect.cross(cv::Vec3d(0, 1, 0)));
  const cv::Vec3d moved = hole_center + 1.0 * across;
  const CircleFit3d held =
      FitCircle3d(options, rect, points.left_px, points.right_px, start, 280, moved);
  ASSERT_TRUE(held.success) << held.message;
  EXPECT_LT(cv::norm((held.center_rect_mm - moved).cross(held.normal_rect)), 0.02);
  EXPECT_NEAR(AngleDeg(held.normal_rect, truth.normal_rect), std::atan(1.0 / 120) * 180 / CV_PI,
              0.15);
}

TEST(CircleFit3d, FailsWithTooFewEdgePoints) {
  const Rectification rect = TestRectification();
  std::mt19937 rng(1);
  const EdgePoints points = Project(rect, TiltedCircle(30), 5, 0, rng);
  const CircleFit3d fit = FitCircle3d(CircleFit3dOptions{}, rect, points.left_px,
                                      points.right_px, {60, -40, 2000}, 30);
  EXPECT_FALSE(fit.success);
  EXPECT_FALSE(fit.message.empty());
}

}  // namespace
}  // namespace drogue
