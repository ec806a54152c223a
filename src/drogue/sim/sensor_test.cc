#include "drogue/sim/sensor.h"

#include <cmath>
#include <cstdio>
#include <functional>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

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

// A sensor with only the options under test: no blur, no noise, unit gains.
SensorOptions PlainSensor() {
  SensorOptions options;
  options.blur_sigma_px = 0;
  options.read_noise_gray = 0;
  options.shot_noise_gray = 0;
  options.gain_right = 1;
  return options;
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
  SensorOptions options = PlainSensor();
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

TEST(ApplySensor, PerCameraGainRatioUpTo2xIsMeasuredOnAFlatPatchWithNoise) {
  SensorOptions options;  // with the default noise
  options.gain_left = 0.6;
  options.gain_right = 1.2;
  const cv::Mat radiance(200, 200, CV_32FC1, cv::Scalar(100));
  const double left = cv::mean(ApplySensor(options, radiance, Camera::kLeft, 1, 0))[0];
  const double right = cv::mean(ApplySensor(options, radiance, Camera::kRight, 1, 0))[0];
  EXPECT_NEAR(right / left, 2.0, 0.01);
  EXPECT_NEAR(left, 60, 0.2);
}

TEST(ApplySensor, VignettingDimsTheCornersByItsFraction) {
  SensorOptions options = PlainSensor();
  options.vignetting = 0.3;
  const cv::Mat radiance(101, 201, CV_32FC1, cv::Scalar(200));
  const cv::Mat image = ApplySensor(options, radiance, Camera::kLeft, 1, 0);
  EXPECT_EQ(image.at<uchar>(50, 100), 200);                         // the center: 1
  EXPECT_EQ(image.at<uchar>(0, 0), 140);                            // a corner: 1 - 0.3
  EXPECT_NEAR(image.at<uchar>(50, 0), 200 * (1 - 0.3 * 100.0 * 100 / (100 * 100 + 50 * 50)), 0.5);
}

TEST(ApplySensor, SaturatesRadianceAboveFullScaleOverTheGain) {
  SensorOptions options = PlainSensor();
  options.gain_left = 2;
  cv::Mat radiance(10, 10, CV_32FC1, cv::Scalar(100));
  radiance.at<float>(5, 5) = 5000;  // a glint
  const cv::Mat image = ApplySensor(options, radiance, Camera::kLeft, 1, 0);
  EXPECT_EQ(image.at<uchar>(5, 5), 255);
  EXPECT_EQ(image.at<uchar>(0, 0), 200);
  EXPECT_EQ(ApplySensor(options, cv::Mat(10, 10, CV_32FC1, cv::Scalar(130)), Camera::kLeft, 1, 0)
                .at<uchar>(3, 3), 255);  // 260 clips
}

TEST(ApplySensor, DefocusSpreadsAPointIntoTheDiscOfConfusion) {
  SensorOptions options = PlainSensor();
  options.focus_distance_mm = 2000;
  options.aperture_mm = 5;
  // c = f * A * |1/z - 1/focus| = 1000 px * 5 mm * (1/400 - 1/2000) / mm = 10 px.
  const double focal_px = 1000, z = 400;
  const double diameter = focal_px * options.aperture_mm * (1 / z - 1 / options.focus_distance_mm);
  ASSERT_NEAR(diameter, 10, 1e-9);
  const double area = CV_PI * diameter * diameter / 4;
  cv::Mat radiance(61, 61, CV_32FC1, cv::Scalar(0));
  radiance.at<float>(30, 30) = static_cast<float>(100 * area);  // the disc's level: ~100
  const cv::Mat image = ApplySensor(options, radiance, Camera::kLeft, 1, 0,
                                    cv::Mat(radiance.size(), CV_32FC1, cv::Scalar(1 / z)), focal_px);
  // The disc's diameter from its area at half level, within the pixel grid's half pixel.
  EXPECT_NEAR(2 * std::sqrt(cv::countNonZero(image >= 50) / CV_PI), diameter, 0.5);
  EXPECT_NEAR(cv::sum(image)[0], 100 * area, 0.03 * 100 * area);  // the light is kept
  EXPECT_NEAR(image.at<uchar>(30, 30), 100, 10);
  // In focus (z = focus): the point stays a point.
  const cv::Mat sharp = ApplySensor(options, radiance, Camera::kLeft, 1, 0,
                                    cv::Mat(radiance.size(), CV_32FC1, cv::Scalar(1 / 2000.0)), focal_px);
  EXPECT_EQ(cv::countNonZero(sharp), 1);
}

TEST(ApplySensor, JpegQualityGivesThePsnrOfItsRange) {
  SensorOptions options = PlainSensor();
  cv::Mat radiance(240, 320, CV_32FC1);
  cv::RNG(5).fill(radiance, cv::RNG::UNIFORM, 0, 255);
  cv::GaussianBlur(radiance, radiance, {0, 0}, 2);  // photo-like texture, std ~ 25 gray
  cv::normalize(radiance, radiance, 20, 235, cv::NORM_MINMAX);
  const cv::Mat raw = ApplySensor(options, radiance, Camera::kLeft, 1, 0);
  double last = 0;
  for (const auto& [quality, low, high] : {std::tuple{10, 24.0, 34.0}, {50, 34.0, 44.0}, {95, 40.0, 55.0}}) {
    options.jpeg_quality = quality;
    const cv::Mat compressed = ApplySensor(options, radiance, Camera::kLeft, 1, 0);
    ASSERT_EQ(compressed.type(), CV_8UC1);
    ASSERT_EQ(compressed.size(), raw.size());
    const double psnr = cv::PSNR(compressed, raw);
    std::printf("jpeg quality %d: PSNR %.1f dB\n", quality, psnr);
    EXPECT_GT(psnr, low) << quality;
    EXPECT_LT(psnr, high) << quality;
    EXPECT_GT(psnr, last) << quality;
    last = psnr;
  }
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
  for (const auto& [field, set] :
       std::vector<std::pair<std::string, std::function<void(SensorOptions&)>>>{
           {"exposure_ms", [](SensorOptions& o) { o.exposure_ms = -1; }},
           {"exposure_subframes", [](SensorOptions& o) { o.exposure_subframes = 6; }},
           {"focus_distance_mm", [](SensorOptions& o) { o.focus_distance_mm = -5; }},
           {"aperture_mm", [](SensorOptions& o) { o.aperture_mm = 0; }},
           {"vignetting", [](SensorOptions& o) { o.vignetting = 1; }},
           {"jpeg_quality", [](SensorOptions& o) { o.jpeg_quality = 101; }}}) {
    SensorOptions bad;
    set(bad);
    try {
      bad.Check();
      ADD_FAILURE() << field << ": expected InputError";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace drogue
