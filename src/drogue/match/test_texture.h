// A seeded random texture for the match tests: Gaussian noise blurred at three scales
// (sigma 1, 2.5 and 6 px), each of unit spread, summed and stretched to 8-bit gray.
#pragma once

#include <cstdint>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace drogue {

inline cv::Mat RandomTexture(cv::Size size, std::uint64_t seed) {
  cv::RNG rng(seed);
  cv::Mat sum = cv::Mat::zeros(size, CV_32F);
  for (double sigma : {1.0, 2.5, 6.0}) {
    cv::Mat noise(size, CV_32F);
    rng.fill(noise, cv::RNG::NORMAL, 0, 1);
    cv::GaussianBlur(noise, noise, cv::Size(), sigma);
    cv::Scalar mean, stddev;
    cv::meanStdDev(noise, mean, stddev);
    sum += noise / stddev[0];
  }
  cv::Mat texture;
  cv::normalize(sum, texture, 0, 255, cv::NORM_MINMAX, CV_8U);
  return texture;
}

}  // namespace drogue
