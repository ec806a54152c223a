#include "drogue/sim/sensor.h"

#include <cmath>

#include <gtest/gtest.h>

#include "drogue/util/error.h"

namespace drogue {
namespace {

cv::Mat Ramp() {
  cv::Mat radiance(120, 160, CV_32FC1);
  for (int v = 0; v < radiance.rows; ++v) {
    for (int u = 0; u < radiance.cols; ++u) radiance.at<float>(v, u) = -20.0f + 1.8f * u + 0.1f * v;
  }
  return radiance;
}

TEST(ApplySensor, DisabledSensorOnlyRoundsAndClips) {
  SensorOptions options;
  options.enabled = false;
  const cv::Mat radiance = Ramp();
  const cv::Mat image = ApplySensor(options, radiance, Camera::kLeft, 1, 0);
  ASSERT_EQ(image.type(), CV_8UC1);
  for (int v = 0; v < radiance.rows; v += 7) {
    for (int u = 0; u < radiance.cols; u += 5) {
      // Rounding to nearest even, as cv::saturate_cast does.
      const double expected = std::clamp(std::nearbyint(radiance.at<float>(v, u)), 0.0f, 255.0f);
      EXPECT_EQ(image.at<uchar>(v, u), expected) << u << "," << v;
    }
  }
}

TEST(ApplySensor, GainScalesTheSignalPerCamera) {
  SensorOptions options;
  options.blur_sigma_px = 0;
  options.read_noise_gray = 0;
  options.shot_noise_gray = 0;
  options.gain_right = 0.9;
  const cv::Mat radiance(10, 10, CV_32FC1, cv::Scalar(200));
  EXPECT_EQ(ApplySensor(options, radiance, Camera::kLeft, 1, 0).at<uchar>(5, 5), 200);
  EXPECT_EQ(ApplySensor(options, radiance, Camera::kRight, 1, 0).at<uchar>(5, 5), 180);
}

TEST(ApplySensor, SameSeedGivesIdenticalImagesAndOtherSeedsDiffer) {
  const SensorOptions options;
  const cv::Mat radiance = Ramp();
  const cv::Mat a = ApplySensor(options, radiance, Camera::kLeft, 7, 3);
  const cv::Mat b = ApplySensor(options, radiance, Camera::kLeft, 7, 3);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0);
  EXPECT_GT(cv::norm(a, ApplySensor(options, radiance, Camera::kLeft, 8, 3), cv::NORM_L1), 0);
  EXPECT_GT(cv::norm(a, ApplySensor(options, radiance, Camera::kLeft, 7, 4), cv::NORM_L1), 0);
}

TEST(ApplySensor, NoiseHasTheModelledVariance) {
  SensorOptions options;
  options.blur_sigma_px = 0;
  options.gain_right = 1;
  options.read_noise_gray = 2;
  options.shot_noise_gray = 0.04;
  constexpr double kSignal = 100;
  const cv::Mat radiance(400, 400, CV_32FC1, cv::Scalar(kSignal));
  // read^2 + shot * signal + quantization 1/12.
  const double expected_sigma = std::sqrt(4 + 0.04 * kSignal + 1.0 / 12);
  cv::Mat left_noise, right_noise;
  ApplySensor(options, radiance, Camera::kLeft, 1, 0).convertTo(left_noise, CV_64F, 1, -kSignal);
  ApplySensor(options, radiance, Camera::kRight, 1, 0).convertTo(right_noise, CV_64F, 1, -kSignal);
  for (const cv::Mat& noise : {left_noise, right_noise}) {
    cv::Scalar mean, sigma;
    cv::meanStdDev(noise, mean, sigma);
    EXPECT_NEAR(mean[0], 0, 0.05);
    EXPECT_NEAR(sigma[0], expected_sigma, 0.03 * expected_sigma);
  }
  // The two cameras draw independent noise.
  EXPECT_LT(std::abs(left_noise.dot(right_noise)) / std::sqrt(left_noise.dot(left_noise) * right_noise.dot(right_noise)), 0.02);
}

TEST(SensorOptions, CheckNamesTheBadField) {
  SensorOptions options;
  options.read_noise_gray = -1;
  try {
    options.Check();
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("read_noise_gray"), std::string::npos);
  }
}

}  // namespace
}  // namespace drogue
