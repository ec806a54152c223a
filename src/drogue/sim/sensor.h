// The camera sensor model of the simulator, applied to a rendered noise-free radiance image,
// in this order: defocus (optional), Gaussian blur (optics), vignetting (optional),
// per-camera gain, shot noise (variance proportional to the signal), Gaussian read noise,
// 8-bit quantization with clipping (saturation: radiance above 255 / gain, such as the sun
// and glints, clips to 255), JPEG compression (optional). Motion blur (exposure_ms) is the
// renderer's (sim/scenario.h averages the sub-frames of the exposure); the other options
// here act on the image alone.
//
// Defocus: a thin lens focused at focus_distance_mm with an aperture of aperture_mm blurs a
// point at depth z into a disc of diameter c = focal_px * aperture_mm * |1/z - 1/focus| px
// (the sky: 1/z = 0). Each pixel takes the image blurred by the discs of its own c (the
// two nearest whole diameters, interpolated linearly): the usual per-pixel layering, which
// lets a blurred background bleed over a sharp foreground's edge.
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
  // Appearance options (issue 12), each off at its default.
  // Exposure time: the image is the mean over `exposure_subframes` sub-frames spread evenly
  // over it, the drogue moving with the frame's velocity (ScenarioFrame); the frame's pose
  // and its ground truth are those at mid-exposure (the middle sub-frame). 0 = instantaneous.
  double exposure_ms = 0;            // ms, [0, 100]
  int exposure_subframes = 7;        // sub-frames of the exposure, odd, [3, 15]
  double focus_distance_mm = 0;      // defocus: the distance in focus, mm (0 = no defocus)
  double aperture_mm = 5;            // defocus: the lens aperture's diameter, mm, (0, 100]
  double vignetting = 0;             // light lost at the image corners: the gain falls as
                                     // 1 - vignetting * (r / r_corner)^2 from the image
                                     // center, [0, 1)
  int jpeg_quality = 0;              // JPEG compression of the delivered image (cv::imencode),
                                     // quality 1..100; 0 = none

  // Throws InputError naming the field: negative sigma or noise, non-positive gain, the
  // appearance options outside the ranges given.
  void Check() const;
};

// Turns `radiance` (CV_32FC1, gray levels, nominally 0..255) into the 8-bit image (CV_8UC1)
// the camera delivers. Defocus needs `inverse_depth` (CV_32FC1, 1/mm, radiance's size: the
// renderer's, RenderOptions::depth_maps) and the camera's focal length `focal_px`.
cv::Mat ApplySensor(const SensorOptions& options, const cv::Mat& radiance, Camera camera,
                    std::uint64_t seed, int frame, const cv::Mat& inverse_depth = cv::Mat(),
                    double focal_px = 0);

}  // namespace drogue
