// Segmentation of the ring cone in the left ROI (paper section 2.1): "the approximate region
// of the image segmentation is determined by the apparent difference gray value of the pixel
// on the step edge, and the depth values of the useless regions other than the ring cone are
// all set to zero. A suitable threshold t divides it out."
//
// The paper does not say which side of t is the ring cone. We choose it from the image: the
// class that holds most pixels of the annulus between 0.5 and 0.95 of the inscribed ellipse
// of the ROI, where a box around a drogue has its ring (the center holds the coupling, the
// corners the background). Matches outside the mask get no depth.
#pragma once

#include <string>

#include <opencv2/core.hpp>

namespace drogue {

struct SegmentationOptions {
  enum class Threshold { kOtsu, kGiven, kNone };
  Threshold threshold = Threshold::kOtsu;  // how t is found; kNone keeps every pixel
  double given_threshold = 128;            // t for kGiven, gray level 0-255
  double blur_sigma_px = 1.5;              // Gaussian smoothing before thresholding, px
  int dilate_px = 2;                       // the mask is grown by this much, px

  void Check() const;
  // Sets threshold (and given_threshold) from "otsu", "none" or a gray level 0..255.
  // Throws InputError naming `what` (the flag or field it came from) for anything else.
  void SetThreshold(const std::string& text, const std::string& what);
};

struct SegmentationResult {
  bool success = false;
  std::string message;
  cv::Mat mask;              // CV_8UC1 of the ROI's size, 255 = ring cone
  double threshold = 0;      // t, gray level
  bool ring_is_bright = true;
  double kept_fraction = 0;  // share of the ROI's pixels in the mask
};

SegmentationResult SegmentRingCone(const SegmentationOptions& options, const cv::Mat& roi_gray);

}  // namespace drogue
