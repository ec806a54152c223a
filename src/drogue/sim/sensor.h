// The camera sensor model of the simulator, applied to a rendered noise-free radiance image:
// Gaussian blur (optics), per-camera gain, shot noise (variance proportional to the signal),
// Gaussian read noise, 8-bit quantization with clipping.
//
// Determinism: each noise source of each camera draws from its own generators, seeded from
// hash(seed, frame, camera, source, row block), so changing one source, camera or frame does
// not shift the others, and the result does not depend on the number of threads.
#pragma once

#include <cstdint>

#include <opencv2/core.hpp>

#include "drogue/camera/rectification.h"  // Camera

namespace drogue {

struct SensorOptions {
  bool enabled = true;               // false: only quantize (noise-free, sharp images)
  double blur_sigma_px = 0.5;        // Gaussian blur of the optics, pixels (0 = none)
  double gain_left = 1.0;            // left camera gain, factor
  double gain_right = 0.97;          // right camera gain, factor
  double read_noise_gray = 1.5;      // read noise standard deviation, gray levels
  double shot_noise_gray = 0.04;     // shot noise variance per gray level of signal (0 = off)

  // Throws InputError naming the field: negative sigma or noise, non-positive gain.
  void Check() const;
};

// Turns `radiance` (CV_32FC1, gray levels, nominally 0..255) into the 8-bit image (CV_8UC1)
// the camera delivers.
cv::Mat ApplySensor(const SensorOptions& options, const cv::Mat& radiance, Camera camera,
                    std::uint64_t seed, int frame);

}  // namespace drogue
