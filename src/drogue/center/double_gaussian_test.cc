#include "drogue/center/double_gaussian.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "drogue/util/error.h"

namespace drogue {
namespace {

// Samples `model` at x = 0, 1, ..., num - 1 (depth-map cells), plus Gaussian noise.
std::vector<cv::Point2d> SampleModel(const DoubleGaussian& model, int num, double noise_sigma,
                                     unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, noise_sigma);
  std::vector<cv::Point2d> samples;
  for (int x = 0; x < num; ++x) samples.emplace_back(x, model(x) + (noise_sigma > 0 ? noise(rng) : 0));
  return samples;
}

// A depth profile as the paper's segmented depth map gives it: depth `z_mm` on the cells of
// two bands [begin, end] and 0 elsewhere.
std::vector<cv::Point2d> TwoBands(int num, int b1, int e1, int b2, int e2, double z_mm) {
  std::vector<cv::Point2d> samples;
  for (int x = 0; x < num; ++x) {
    const bool on = (x >= b1 && x <= e1) || (x >= b2 && x <= e2);
    samples.emplace_back(x, on ? z_mm : 0.0);
  }
  return samples;
}

const DoubleGaussian kTruth{3000, 30.3, 4.2, 2800, 71.6, 6.1, 0};

TEST(DoubleGaussianFit, RecoversBothPeaksFromNoiseFreeProfile) {
  const auto result = FitDoubleGaussian({}, SampleModel(kTruth, 110, 0, 1));
  ASSERT_TRUE(result.success) << result.message;
  constexpr double kTol = 1e-6;
  EXPECT_NEAR(result.model.amplitude1, kTruth.amplitude1, kTol * 1000);
  EXPECT_NEAR(result.model.mean1, kTruth.mean1, kTol);
  EXPECT_NEAR(result.model.sigma1, kTruth.sigma1, kTol);
  EXPECT_NEAR(result.model.amplitude2, kTruth.amplitude2, kTol * 1000);
  EXPECT_NEAR(result.model.mean2, kTruth.mean2, kTol);
  EXPECT_NEAR(result.model.sigma2, kTruth.sigma2, kTol);
  EXPECT_EQ(result.model.offset, 0.0);
  EXPECT_LT(result.rms_residual, 1e-3);  // mm, of amplitudes near 3000 mm
  EXPECT_EQ(result.num_points, 110);
  EXPECT_GT(result.iterations, 0);
}

TEST(DoubleGaussianFit, RecoversBothPeaksFromNoisyProfileWithMatchingStddev) {
  constexpr double kNoiseMm = 60;  // 2% of the amplitude
  const auto result = FitDoubleGaussian({}, SampleModel(kTruth, 110, kNoiseMm, 7));
  ASSERT_TRUE(result.success) << result.message;
  EXPECT_NEAR(result.rms_residual, kNoiseMm, 0.2 * kNoiseMm);
  // Within 4 reported standard deviations, and the deviations are small and non-zero.
  EXPECT_NEAR(result.model.mean1, kTruth.mean1, 4 * result.stddev.mean1);
  EXPECT_NEAR(result.model.mean2, kTruth.mean2, 4 * result.stddev.mean2);
  EXPECT_NEAR(result.model.sigma1, kTruth.sigma1, 4 * result.stddev.sigma1);
  EXPECT_NEAR(result.model.sigma2, kTruth.sigma2, 4 * result.stddev.sigma2);
  EXPECT_GT(result.stddev.mean1, 0.0);
  EXPECT_LT(result.stddev.mean1, 0.3);
  EXPECT_LT(result.stddev.mean2, 0.3);
}

TEST(DoubleGaussianFit, OrdersPeaksByMeanWhateverTheirHeights) {
  const DoubleGaussian truth{1000, 20, 3, 4000, 60, 5, 0};
  const auto result = FitDoubleGaussian({}, SampleModel(truth, 90, 0, 1));
  ASSERT_TRUE(result.success) << result.message;
  EXPECT_LT(result.model.mean1, result.model.mean2);
  EXPECT_NEAR(result.model.amplitude1, 1000, 1e-3);
  EXPECT_NEAR(result.model.amplitude2, 4000, 1e-3);
}

TEST(DoubleGaussianFit, FitsOffsetWhenAsked) {
  DoubleGaussian truth = kTruth;
  truth.offset = 500;
  DoubleGaussianFitOptions options;
  options.fit_offset = true;
  const auto result = FitDoubleGaussian(options, SampleModel(truth, 110, 10, 3));
  ASSERT_TRUE(result.success) << result.message;
  EXPECT_NEAR(result.model.offset, 500, 4 * result.stddev.offset);
  EXPECT_GT(result.stddev.offset, 0.0);
  EXPECT_NEAR(result.model.mean1, truth.mean1, 0.1);
}

TEST(DoubleGaussianFit, CauchyLossIgnoresSpikes) {
  auto samples = SampleModel(kTruth, 110, 20, 5);
  for (int x : {5, 50, 51, 95}) samples[x].y = 3500;  // stray depth values
  DoubleGaussianFitOptions options;
  options.loss = RobustLoss::kCauchy;
  options.loss_scale = 50;
  const auto robust = FitDoubleGaussian(options, samples);
  ASSERT_TRUE(robust.success) << robust.message;
  EXPECT_NEAR(robust.model.mean1, kTruth.mean1, 0.1);
  EXPECT_NEAR(robust.model.mean2, kTruth.mean2, 0.1);
  EXPECT_NEAR(robust.model.sigma1, kTruth.sigma1, 0.1);
}

TEST(DoubleGaussianFit, FitsTwoFlatBandsOfTheSegmentedDepthMap) {
  // Bands of 16 and 11 cells: centers 27.5 and 65, each side on its own band.
  const auto result = FitDoubleGaussian({}, TwoBands(100, 20, 35, 60, 70, 3000));
  ASSERT_TRUE(result.success) << result.message;
  EXPECT_NEAR(result.model.mean1, 27.5, 1e-3);
  EXPECT_NEAR(result.model.mean2, 65.0, 1e-3);
  EXPECT_GT(result.model.sigma1, result.model.sigma2);
}

TEST(DoubleGaussianFit, FitsBandsWithCellsMissingInsideWhenTheyAreLeftOut) {
  // Sparse matches: every third cell of each band has no depth. The caller leaves such cells
  // out (they are unknown, not background); the bands' means still come back.
  std::vector<cv::Point2d> samples;
  for (const auto& s : TwoBands(100, 20, 35, 60, 70, 3000)) {
    if (s.y == 0 || static_cast<int>(s.x) % 3 != 0) samples.push_back(s);
  }
  const auto result = FitDoubleGaussian({}, samples);
  ASSERT_TRUE(result.success) << result.message;
  EXPECT_NEAR(result.model.mean1, 27.5, 0.25);
  EXPECT_NEAR(result.model.mean2, 65.0, 0.25);
}

TEST(DoubleGaussianFit, FailsCleanlyOnEmptyProfile) {
  const auto result = FitDoubleGaussian({}, {});
  EXPECT_FALSE(result.success);
  EXPECT_FALSE(result.message.empty());
}

TEST(DoubleGaussianFit, FailsWithTooFewForegroundPoints) {
  const auto result = FitDoubleGaussian({}, TwoBands(100, 20, 22, 60, 61, 3000));
  EXPECT_FALSE(result.success);
  EXPECT_EQ(result.message, "too few foreground points");
}

TEST(DoubleGaussianFit, FailsWhenTheProfileHasOnlyOneBump) {
  const DoubleGaussian single{3000, 50, 6, 0, 0, 1, 0};
  const auto result = FitDoubleGaussian({}, SampleModel(single, 100, 0, 1));
  EXPECT_FALSE(result.success);
  EXPECT_TRUE(std::isfinite(result.model.mean1) && std::isfinite(result.model.mean2));
}

TEST(DoubleGaussianFit, FailsWhenAllForegroundIsAtOnePosition) {
  std::vector<cv::Point2d> samples(20, cv::Point2d(5, 0));
  for (int i = 0; i < 10; ++i) samples[i].y = 3000;
  const auto result = FitDoubleGaussian({}, samples);
  EXPECT_FALSE(result.success);
}

TEST(DoubleGaussianFit, RejectsNonFiniteSamples) {
  auto samples = SampleModel(kTruth, 110, 0, 1);
  samples[3].y = std::nan("");
  EXPECT_FALSE(FitDoubleGaussian({}, samples).success);
}

TEST(DoubleGaussianFitOptions, CheckNamesTheBadField) {
  DoubleGaussianFitOptions options;
  options.loss_scale = 0;
  try {
    options.Check();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("loss_scale"), std::string::npos);
  }
}

}  // namespace
}  // namespace drogue
